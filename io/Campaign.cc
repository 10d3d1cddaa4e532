#include "Campaign.h"

#include "Error.h"

namespace sgf {
CampaignSpec loadCampaign(const std::string& path) { badInput(path + ": campaign files are not read yet"); }
}  // namespace sgf
