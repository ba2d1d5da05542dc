// graspd/server/service/candidate_conversion.h: planned grasps, domain -> proto.
#pragma once

#include <string>

#include "graspd/v1/types.pb.h"
#include "server/plugin/sdk/grasp_style.h"

namespace graspd::service {

v1::GraspCandidate ToProto(const plugin::GraspCandidate& candidate, const std::string& style,
                           int index);

}  // namespace graspd::service
