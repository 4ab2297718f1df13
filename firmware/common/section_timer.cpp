#include "firmware/common/section_timer.hpp"

namespace aca {

SectionTimer& ik_section_timer() {
  static SectionTimer timer;
  return timer;
}

}  // namespace aca
