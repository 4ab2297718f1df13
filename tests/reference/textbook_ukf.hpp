#pragma once
// Textbook unscented Kalman filter with dynamic-size Eigen: the oracle the firmware filter is
// compared against (tests) and the baseline of BM_UkfTextbook. Straight from eq. 1-14 of
// Du et al. 2018: all 2n+1 sigma points, full weighted sums, Eigen's LLT, no structure exploited.
// The measurement update redraws sigma points from the predicted mean and covariance (Wan & van
// der Merwe 2000), so that the process noise enters the innovation covariance.
#include <Eigen/Dense>
#include <functional>
#include <vector>

namespace aca::reference {

using Function = std::function<Eigen::VectorXd(const Eigen::VectorXd&)>;

class TextbookUkf {
 public:
  TextbookUkf(int n, double alpha, double beta, double kappa);

  void predict(const Function& f, const Eigen::MatrixXd& q);
  void update(const Function& h, const Eigen::VectorXd& z, const Eigen::MatrixXd& r);

  Eigen::VectorXd x;
  Eigen::MatrixXd p;

 private:
  Eigen::MatrixXd sigma_points() const;
  int n_;
  double lambda_, alpha_, beta_;
};

// The paper's process model (eq. 15, 20) written independently of the firmware: rotations from
// Eigen's AngleAxis, R = Rz(psi) Ry(Gamma) Rx(phi) of dt * theta.
Eigen::VectorXd skeleton_process(const Eigen::VectorXd& x, double dt,
                                 const std::vector<int>& parent);

// h for the joints listed in `joints`: their positions, stacked.
Eigen::VectorXd skeleton_positions(const Eigen::VectorXd& x, const std::vector<int>& joints);

}  // namespace aca::reference
