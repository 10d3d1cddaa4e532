#pragma once
// Placeholder: the campaign schema (issue 2) is being written; see Campaign.cc.
#include <string>

namespace sgf {
struct CampaignSpec {
  std::string name;
};
CampaignSpec loadCampaign(const std::string& path);
}  // namespace sgf
