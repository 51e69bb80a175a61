// ParaView output: one VTK XML UnstructuredGrid (.vtu, base64 binary) per frame, and a .pvd
// collection listing the frames with their times.
#pragma once
#include <string>
#include <vector>

#include "core/particles.hpp"

namespace sedsph {

// Written atomically (io/atomic_file.hpp) and streamed: a frame costs no memory per particle.
void write_vtu(const std::string& path, const Particles& p, double time);

struct PvdEntry {
  double time;
  std::string file;  // relative to the .pvd
};
std::string pvd_document(const std::vector<PvdEntry>& frames);

}  // namespace sedsph
