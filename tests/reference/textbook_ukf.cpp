#include "tests/reference/textbook_ukf.hpp"

#include <Eigen/Geometry>

namespace aca::reference {

TextbookUkf::TextbookUkf(int n, double alpha, double beta, double kappa)
    : x(Eigen::VectorXd::Zero(n)),
      p(Eigen::MatrixXd::Identity(n, n)),
      n_(n),
      lambda_(alpha * alpha * (n + kappa) - n),
      alpha_(alpha),
      beta_(beta) {}

Eigen::MatrixXd TextbookUkf::sigma_points() const {
  const Eigen::MatrixXd l = p.llt().matrixL();
  const double c = std::sqrt(n_ + lambda_);
  Eigen::MatrixXd s(n_, 2 * n_ + 1);
  s.col(0) = x;
  for (int i = 0; i < n_; ++i) {
    s.col(1 + i) = x + c * l.col(i);
    s.col(1 + n_ + i) = x - c * l.col(i);
  }
  return s;
}

namespace {

struct Weights {
  Eigen::VectorXd m, c;
};

Weights weights(int n, double lambda, double alpha, double beta) {
  Weights w{Eigen::VectorXd::Constant(2 * n + 1, 1.0 / (2 * (n + lambda))),
            Eigen::VectorXd::Constant(2 * n + 1, 1.0 / (2 * (n + lambda)))};
  w.m(0) = lambda / (n + lambda);
  w.c(0) = lambda / (n + lambda) + (1 - alpha * alpha + beta);
  return w;
}

}  // namespace

void TextbookUkf::predict(const Function& f, const Eigen::MatrixXd& q) {
  const Eigen::MatrixXd s = sigma_points();
  const Weights w = weights(n_, lambda_, alpha_, beta_);
  Eigen::MatrixXd y(n_, s.cols());
  for (int i = 0; i < s.cols(); ++i) y.col(i) = f(s.col(i));
  x = y * w.m;
  const Eigen::MatrixXd dev = y.colwise() - x;
  p = dev * w.c.asDiagonal() * dev.transpose() + q;
}

void TextbookUkf::update(const Function& h, const Eigen::VectorXd& z, const Eigen::MatrixXd& r) {
  const Eigen::MatrixXd s = sigma_points();
  const Weights w = weights(n_, lambda_, alpha_, beta_);
  Eigen::MatrixXd zs(z.size(), s.cols());
  for (int i = 0; i < s.cols(); ++i) zs.col(i) = h(s.col(i));
  const Eigen::VectorXd zhat = zs * w.m;
  const Eigen::MatrixXd dz = zs.colwise() - zhat;
  const Eigen::MatrixXd dx = s.colwise() - x;
  const Eigen::MatrixXd pzz = dz * w.c.asDiagonal() * dz.transpose() + r;
  const Eigen::MatrixXd pxz = dx * w.c.asDiagonal() * dz.transpose();
  const Eigen::MatrixXd k = pxz * pzz.inverse();
  x += k * (z - zhat);
  p -= k * pzz * k.transpose();
}

Eigen::VectorXd skeleton_process(const Eigen::VectorXd& x, double dt,
                                 const std::vector<int>& parent) {
  Eigen::VectorXd y = x;
  y.segment<3>(0) = x.segment<3>(0) + dt * x.segment<3>(3);
  for (std::size_t i = 1; i < parent.size(); ++i) {
    const int row = 6 * static_cast<int>(i), prow = 6 * parent[i];
    const Eigen::Vector3d a = dt * x.segment<3>(row + 3);
    const Eigen::Matrix3d rot = (Eigen::AngleAxisd(a.z(), Eigen::Vector3d::UnitZ()) *
                                 Eigen::AngleAxisd(a.y(), Eigen::Vector3d::UnitY()) *
                                 Eigen::AngleAxisd(a.x(), Eigen::Vector3d::UnitX()))
                                    .toRotationMatrix();
    y.segment<3>(row) = y.segment<3>(prow) + rot * (x.segment<3>(row) - x.segment<3>(prow));
  }
  return y;
}

Eigen::VectorXd skeleton_positions(const Eigen::VectorXd& x, const std::vector<int>& joints) {
  Eigen::VectorXd z(3 * static_cast<int>(joints.size()));
  for (std::size_t k = 0; k < joints.size(); ++k)
    z.segment<3>(3 * static_cast<int>(k)) = x.segment<3>(6 * joints[k]);
  return z;
}

}  // namespace aca::reference
