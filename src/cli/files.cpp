// Helpers shared by the subcommands: whole-file writes, trace poses.
#include <cstdio>
#include <fstream>

#include "commands.h"

namespace octoguard::cli {

bool WriteWhole(const std::string& path, const std::string& text) {
  const std::string tmp = path + ".tmp";
  {
    std::ofstream out(tmp, std::ios::binary);
    out << text;
    out.close();
    if (!out) {
      std::remove(tmp.c_str());
      return false;
    }
  }
  if (std::rename(tmp.c_str(), path.c_str()) != 0) {
    std::remove(tmp.c_str());
    return false;
  }
  return true;
}

void PosesOfRow(const TraceReader& t, const TraceRow& row, std::vector<ObjectPose>* poses) {
  poses->resize(t.object_ids().size());
  for (std::size_t k = 0; k < poses->size(); ++k) {
    const auto& p = row.poses[k];
    (*poses)[k] = {t.object_ids()[k], PoseFromXyzRpy(Vec3(p[0], p[1], p[2]), Vec3(p[3], p[4], p[5]))};
  }
}

}  // namespace octoguard::cli
