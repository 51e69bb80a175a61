#include "io/vtu.hpp"

#include <cstdint>
#include <cstdio>
#include <sstream>
#include <string>
#include <vector>

#include "io/atomic_file.hpp"

namespace sedsph {

namespace {

// Base64 of a byte stream, written to the file as it comes (3 bytes -> 4 characters).
class Base64 {
 public:
  explicit Base64(AtomicFile& f) : f_(f) {}
  void put(const void* data, std::size_t len) {
    const auto* b = static_cast<const unsigned char*>(data);
    for (std::size_t i = 0; i < len; ++i) {
      pending_[n_++] = b[i];
      if (n_ == 3) {
        emit(3);
        n_ = 0;
      }
    }
  }
  void finish() {  // the last one or two bytes, padded with '='
    if (n_ == 0) return;
    for (int k = n_; k < 3; ++k) pending_[k] = 0;
    emit(n_);
    n_ = 0;
  }

 private:
  void emit(int bytes) {
    static const char* tbl = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
    const std::uint32_t v = (pending_[0] << 16) | (pending_[1] << 8) | pending_[2];
    f_.put(tbl[(v >> 18) & 63]);
    f_.put(tbl[(v >> 12) & 63]);
    f_.put(bytes > 1 ? tbl[(v >> 6) & 63] : '=');
    f_.put(bytes > 2 ? tbl[v & 63] : '=');
  }
  AtomicFile& f_;
  unsigned char pending_[3] = {0, 0, 0};
  int n_ = 0;
};

template <class T>
const char* vtk_type();
template <>
const char* vtk_type<double>() {
  return "Float64";
}
template <>
const char* vtk_type<std::int32_t>() {
  return "Int32";
}
template <>
const char* vtk_type<std::uint8_t>() {
  return "UInt8";
}

// One DataArray of VTK binary inline data: a UInt32 byte count, then the raw little-endian
// values, base64'd together, streamed to the file (a frame is never held in memory).
template <class T, class Get>
void array(AtomicFile& out, const char* name, int comps, std::size_t n, Get get) {
  out.write(std::string("        <DataArray type=\"") + vtk_type<T>() + "\" Name=\"" + name +
            "\" NumberOfComponents=\"" + std::to_string(comps) + "\" format=\"binary\">\n");
  const std::uint32_t bytes = static_cast<std::uint32_t>(n * comps * sizeof(T));
  Base64 b64(out);
  b64.put(&bytes, sizeof(bytes));
  for (std::size_t i = 0; i < n; ++i)
    for (int k = 0; k < comps; ++k) {
      const T v = get(i, k);
      b64.put(&v, sizeof(T));
    }
  b64.finish();
  out.write("\n        </DataArray>\n");
}

}  // namespace

void write_vtu(const std::string& path, const Particles& p, double time) {
  const std::size_t n = p.size();
  AtomicFile out(path);
  char head[512];
  std::snprintf(head, sizeof head,
                "<?xml version=\"1.0\"?>\n"
                "<VTKFile type=\"UnstructuredGrid\" version=\"1.0\" byte_order=\"LittleEndian\" "
                "header_type=\"UInt32\">\n"
                "  <UnstructuredGrid>\n    <FieldData>\n"
                "      <DataArray type=\"Float64\" Name=\"TimeValue\" NumberOfTuples=\"1\" "
                "format=\"ascii\">%.17g"
                "</DataArray>\n    </FieldData>\n"
                "    <Piece NumberOfPoints=\"%zu\" NumberOfCells=\"%zu\">\n"
                "      <PointData Scalars=\"density\" Vectors=\"velocity\">\n",
                time, n, n);
  out.write(head);
  auto vec3 = [](const Vec& v, int k) { return k < kDim ? v[k] : 0.0; };
  array<double>(out, "velocity", 3, n, [&](std::size_t i, int k) { return vec3(p.vel[i], k); });
  array<double>(out, "speed", 1, n, [&](std::size_t i, int) { return norm(p.vel[i]); });
  array<double>(out, "density", 1, n, [&](std::size_t i, int) { return p.rho[i]; });
  array<double>(out, "mass", 1, n, [&](std::size_t i, int) { return p.mass[i]; });
  array<double>(out, "pressure", 1, n, [&](std::size_t i, int) { return p.press[i]; });
  // fluid phase index as in the case file, -1 for boundary particles
  array<std::int32_t>(out, "phase", 1, n, [&](std::size_t i, int) {
    return p.kind[i] == Kind::Fluid ? static_cast<std::int32_t>(p.phase[i]) : -1;
  });
  array<double>(out, "viscosity", 1, n, [&](std::size_t i, int) { return p.eta[i]; });
  // (a case without SPS or sediment has no velocity-gradient fields: all 0)
  const bool rh = p.rheology_fields;
  array<double>(out, "shear_rate", 1, n,
                [&](std::size_t i, int) { return rh ? p.shear_rate[i] : 0.0; });
  array<double>(out, "yield_stress", 1, n,
                [&](std::size_t i, int) { return rh ? p.tau_y[i] : 0.0; });
  array<double>(out, "concentration", 1, n,
                [&](std::size_t i, int) { return rh ? p.conc[i] : 0.0; });
  if (p.pore_state) {  // (a case with the pore-pressure feedback: docs/MODEL_PORE_PRESSURE.md)
    array<double>(out, "volume_fraction", 1, n, [&](std::size_t i, int) { return p.phi[i]; });
    array<double>(out, "excess_pore_pressure", 1, n,
                  [&](std::size_t i, int) { return p.p_excess[i]; });
  }
  array<std::int32_t>(out, "id", 1, n,
                      [&](std::size_t i, int) { return static_cast<std::int32_t>(p.id[i]); });
  out.write("      </PointData>\n      <Points>\n");
  array<double>(out, "Points", 3, n, [&](std::size_t i, int k) { return vec3(p.pos[i], k); });
  out.write("      </Points>\n      <Cells>\n");
  array<std::int32_t>(out, "connectivity", 1, n,
                      [](std::size_t i, int) { return static_cast<std::int32_t>(i); });
  array<std::int32_t>(out, "offsets", 1, n,
                      [](std::size_t i, int) { return static_cast<std::int32_t>(i + 1); });
  array<std::uint8_t>(out, "types", 1, n,
                      [](std::size_t, int) { return std::uint8_t{1}; });  // VTK_VERTEX
  out.write("      </Cells>\n    </Piece>\n  </UnstructuredGrid>\n</VTKFile>\n");
  out.commit();
}

std::string pvd_document(const std::vector<PvdEntry>& frames) {
  std::ostringstream os;
  os.precision(12);
  os << "<?xml version=\"1.0\"?>\n<VTKFile type=\"Collection\" version=\"0.1\" "
        "byte_order=\"LittleEndian\">\n"
     << "  <Collection>\n";
  for (const auto& f : frames)
    os << "    <DataSet timestep=\"" << f.time << "\" group=\"\" part=\"0\" file=\"" << f.file
       << "\"/>\n";
  os << "  </Collection>\n</VTKFile>\n";
  return os.str();
}

}  // namespace sedsph
