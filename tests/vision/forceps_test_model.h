// The forceps model the tracker tests share: 50 rendered frames (32 trees, strict PCP ~0.99 on the tests'
// sequences); `smart-trocar eval forceps` trains the 120-frame model. CTest runs each case in its own
// process, so each case that asks trains it once.
#pragma once
#include <memory>

#include "vision/forceps/forceps_model.h"

namespace st::testing {

inline std::shared_ptr<const vision::ForcepsModel> ForcepsTestModel() {
  static const auto model = [] {
    vision::ForcepsTrainingOptions o;
    o.frames = 50;
    return std::make_shared<const vision::ForcepsModel>(vision::TrainForcepsModel(o));
  }();
  return model;
}

}  // namespace st::testing
