#include "spot_wbc/gait_input.h"

#include <stdexcept>

namespace spot_wbc {

std::vector<StepSpec> StepsFromStances(const std::vector<spot_kinematics::Stance>& stances) {
  if (stances.size() < 2) {
    throw std::invalid_argument("a gait of " + std::to_string(stances.size()) +
                                " stance(s) has no step (at least 2 stances expected)");
  }
  std::vector<StepSpec> steps;
  auto state = [](const spot_kinematics::Stance& s) {
    StanceState st;
    st.feet = s.feet;
    st.body = s.body;
    st.q = s.q;
    if (s.support) st.support_body = s.support->body;
    return st;
  };
  for (std::size_t k = 1; k < stances.size(); ++k) {
    if (!stances[k].swing) throw std::invalid_argument("stance " + std::to_string(k) + " has no swing leg");
    StepSpec sp;
    sp.start = state(stances[k - 1]);
    sp.end = state(stances[k]);
    sp.swing = *stances[k].swing;
    steps.push_back(sp);
  }
  return steps;
}

}  // namespace spot_wbc
