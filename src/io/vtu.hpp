// ParaView output: one VTK XML UnstructuredGrid (.vtu, base64 binary) per frame, and a .pvd
// collection listing the frames with their times.
#pragma once
#include <string>
#include <vector>

#include "core/particles.hpp"
#include "io/config.hpp"

namespace sedsph {

std::string vtu_document(const Particles& p, const Config& cfg, double time);

struct PvdEntry {
  double time;
  std::string file;  // relative to the .pvd
};
std::string pvd_document(const std::vector<PvdEntry>& frames);

}  // namespace sedsph
