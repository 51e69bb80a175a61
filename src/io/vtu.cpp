#include "io/vtu.hpp"

#include <cstdint>
#include <cstdio>
#include <cstring>
#include <sstream>
#include <string>
#include <vector>

namespace sedsph {

namespace {

// Appends the base64 of data[0, len) to out.
void base64_append(std::string& out, const unsigned char* data, std::size_t len) {
  static const char* tbl = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::size_t i = 0;
  for (; i + 2 < len; i += 3) {
    const std::uint32_t v = (data[i] << 16) | (data[i + 1] << 8) | data[i + 2];
    out += tbl[(v >> 18) & 63]; out += tbl[(v >> 12) & 63]; out += tbl[(v >> 6) & 63]; out += tbl[v & 63];
  }
  if (i < len) {
    std::uint32_t v = data[i] << 16;
    if (i + 1 < len) v |= data[i + 1] << 8;
    out += tbl[(v >> 18) & 63]; out += tbl[(v >> 12) & 63];
    out += i + 1 < len ? tbl[(v >> 6) & 63] : '=';
    out += '=';
  }
}

template <class T> const char* vtk_type();
template <> const char* vtk_type<double>() { return "Float64"; }
template <> const char* vtk_type<std::int32_t>() { return "Int32"; }
template <> const char* vtk_type<std::uint8_t>() { return "UInt8"; }

// One DataArray of VTK binary inline data (a UInt32 byte count, then the raw little-endian values,
// base64'd together), filled one field at a time through a reused byte buffer: a frame costs the
// document and one field's bytes, not a copy of every field.
template <class T, class Get>
void array(std::string& out, std::vector<unsigned char>& buf, const char* name, int comps, std::size_t n, Get get) {
  out += "        <DataArray type=\"";
  out += vtk_type<T>();
  out += "\" Name=\"";
  out += name;
  out += "\" NumberOfComponents=\"" + std::to_string(comps) + "\" format=\"binary\">\n";
  const std::uint32_t bytes = static_cast<std::uint32_t>(n * comps * sizeof(T));
  buf.resize(sizeof(bytes) + bytes);
  std::memcpy(buf.data(), &bytes, sizeof(bytes));
  unsigned char* dst = buf.data() + sizeof(bytes);
  for (std::size_t i = 0; i < n; ++i)
    for (int k = 0; k < comps; ++k, dst += sizeof(T)) {
      const T v = get(i, k);
      std::memcpy(dst, &v, sizeof(T));
    }
  base64_append(out, buf.data(), buf.size());
  out += "\n        </DataArray>\n";
}

}  // namespace

std::string vtu_document(const Particles& p, const Config& cfg, double time) {
  (void)cfg;
  const std::size_t n = p.size();
  std::string out;
  // 13 doubles, 4 ints and a byte per particle and 15 byte counts, base64 (4/3, rounded up per
  // array), plus the XML around them: one allocation, no growth
  out.reserve((n * (13 * 8 + 4 * 4 + 1) + 15 * 4) * 4 / 3 + 15 * 4 + 8192);
  std::vector<unsigned char> buf;
  char head[512];
  std::snprintf(head, sizeof head,
                "<?xml version=\"1.0\"?>\n"
                "<VTKFile type=\"UnstructuredGrid\" version=\"1.0\" byte_order=\"LittleEndian\" header_type=\"UInt32\">\n"
                "  <UnstructuredGrid>\n    <FieldData>\n"
                "      <DataArray type=\"Float64\" Name=\"TimeValue\" NumberOfTuples=\"1\" format=\"ascii\">%.17g"
                "</DataArray>\n    </FieldData>\n"
                "    <Piece NumberOfPoints=\"%zu\" NumberOfCells=\"%zu\">\n"
                "      <PointData Scalars=\"density\" Vectors=\"velocity\">\n",
                time, n, n);
  out += head;
  auto vec3 = [](const Vec& v, int k) { return k < kDim ? v[k] : 0.0; };
  array<double>(out, buf, "velocity", 3, n, [&](std::size_t i, int k) { return vec3(p.vel[i], k); });
  array<double>(out, buf, "speed", 1, n, [&](std::size_t i, int) { return norm(p.vel[i]); });
  array<double>(out, buf, "density", 1, n, [&](std::size_t i, int) { return p.rho[i]; });
  array<double>(out, buf, "pressure", 1, n, [&](std::size_t i, int) { return p.press[i]; });
  // fluid phase index as in the case file, -1 for boundary particles
  array<std::int32_t>(out, buf, "phase", 1, n, [&](std::size_t i, int) {
    return p.kind[i] == Kind::Fluid ? static_cast<std::int32_t>(p.phase[i]) : -1;
  });
  array<double>(out, buf, "viscosity", 1, n, [&](std::size_t i, int) { return p.eta[i]; });
  array<double>(out, buf, "shear_rate", 1, n, [&](std::size_t i, int) { return p.shear_rate[i]; });
  array<double>(out, buf, "yield_stress", 1, n, [&](std::size_t i, int) { return p.tau_y[i]; });
  array<double>(out, buf, "concentration", 1, n, [&](std::size_t i, int) { return p.conc[i]; });
  array<std::int32_t>(out, buf, "id", 1, n, [&](std::size_t i, int) { return static_cast<std::int32_t>(p.id[i]); });
  out += "      </PointData>\n      <Points>\n";
  array<double>(out, buf, "Points", 3, n, [&](std::size_t i, int k) { return vec3(p.pos[i], k); });
  out += "      </Points>\n      <Cells>\n";
  array<std::int32_t>(out, buf, "connectivity", 1, n, [](std::size_t i, int) { return static_cast<std::int32_t>(i); });
  array<std::int32_t>(out, buf, "offsets", 1, n, [](std::size_t i, int) { return static_cast<std::int32_t>(i + 1); });
  array<std::uint8_t>(out, buf, "types", 1, n, [](std::size_t, int) { return std::uint8_t{1}; });  // VTK_VERTEX
  out += "      </Cells>\n    </Piece>\n  </UnstructuredGrid>\n</VTKFile>\n";
  return out;
}

std::string pvd_document(const std::vector<PvdEntry>& frames) {
  std::ostringstream os;
  os.precision(12);
  os << "<?xml version=\"1.0\"?>\n<VTKFile type=\"Collection\" version=\"0.1\" byte_order=\"LittleEndian\">\n"
     << "  <Collection>\n";
  for (const auto& f : frames)
    os << "    <DataSet timestep=\"" << f.time << "\" group=\"\" part=\"0\" file=\"" << f.file << "\"/>\n";
  os << "  </Collection>\n</VTKFile>\n";
  return os.str();
}

}  // namespace sedsph
