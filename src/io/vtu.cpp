#include "io/vtu.hpp"

#include <cstdint>
#include <cstring>
#include <sstream>

namespace sedsph {

namespace {

std::string base64(const unsigned char* data, std::size_t len) {
  static const char* tbl = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string out;
  out.reserve((len + 2) / 3 * 4);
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
  return out;
}

// VTK binary inline data: a UInt32 byte count, then the raw little-endian values, base64'd together.
template <class T>
std::string encode(const std::vector<T>& v) {
  const std::uint32_t bytes = static_cast<std::uint32_t>(v.size() * sizeof(T));
  std::vector<unsigned char> buf(sizeof(bytes) + bytes);
  std::memcpy(buf.data(), &bytes, sizeof(bytes));
  if (bytes) std::memcpy(buf.data() + sizeof(bytes), v.data(), bytes);
  return base64(buf.data(), buf.size());
}

template <class T> const char* vtk_type();
template <> const char* vtk_type<double>() { return "Float64"; }
template <> const char* vtk_type<std::int32_t>() { return "Int32"; }
template <> const char* vtk_type<std::uint8_t>() { return "UInt8"; }

template <class T>
void array(std::ostringstream& os, const char* name, int comps, const std::vector<T>& v) {
  os << "        <DataArray type=\"" << vtk_type<T>() << "\" Name=\"" << name << "\" NumberOfComponents=\"" << comps
     << "\" format=\"binary\">\n" << encode(v) << "\n        </DataArray>\n";
}

}  // namespace

std::string vtu_document(const Particles& p, const Config& cfg, double time) {
  (void)cfg;
  const std::size_t n = p.size();
  std::vector<double> pts(3 * n), vel(3 * n);
  std::vector<double> rho(n), press(n), eta(n), shear(n), tauy(n), conc(n), speed(n);
  std::vector<std::int32_t> phase(n), id(n), conn(n), offs(n);
  std::vector<std::uint8_t> types(n, 1);  // VTK_VERTEX
  for (std::size_t i = 0; i < n; ++i) {
    pts[3 * i] = p.pos[i][0]; pts[3 * i + 1] = p.pos[i][1]; pts[3 * i + 2] = 0;
    vel[3 * i] = p.vel[i][0]; vel[3 * i + 1] = p.vel[i][1]; vel[3 * i + 2] = 0;
    rho[i] = p.rho[i]; press[i] = p.press[i]; eta[i] = p.eta[i]; shear[i] = p.shear_rate[i];
    tauy[i] = p.tau_y[i]; conc[i] = p.conc[i]; speed[i] = norm(p.vel[i]);
    phase[i] = p.kind[i] == Kind::Fluid ? p.phase[i] : -1;
    id[i] = static_cast<std::int32_t>(p.id[i]);
    conn[i] = static_cast<std::int32_t>(i);
    offs[i] = static_cast<std::int32_t>(i + 1);
  }
  std::ostringstream os;
  os.precision(17);
  os << "<?xml version=\"1.0\"?>\n"
     << "<VTKFile type=\"UnstructuredGrid\" version=\"1.0\" byte_order=\"LittleEndian\" header_type=\"UInt32\">\n"
     << "  <UnstructuredGrid>\n"
     << "    <FieldData>\n"
     << "      <DataArray type=\"Float64\" Name=\"TimeValue\" NumberOfTuples=\"1\" format=\"ascii\">" << time
     << "</DataArray>\n    </FieldData>\n"
     << "    <Piece NumberOfPoints=\"" << n << "\" NumberOfCells=\"" << n << "\">\n"
     << "      <PointData Scalars=\"density\" Vectors=\"velocity\">\n";
  array(os, "velocity", 3, vel);
  array(os, "speed", 1, speed);
  array(os, "density", 1, rho);
  array(os, "pressure", 1, press);
  array(os, "phase", 1, phase);  // fluid phase index as in the case file, -1 for boundary particles
  array(os, "viscosity", 1, eta);
  array(os, "shear_rate", 1, shear);
  array(os, "yield_stress", 1, tauy);
  array(os, "concentration", 1, conc);
  array(os, "id", 1, id);
  os << "      </PointData>\n      <Points>\n";
  array(os, "Points", 3, pts);
  os << "      </Points>\n      <Cells>\n";
  array(os, "connectivity", 1, conn);
  array(os, "offsets", 1, offs);
  array(os, "types", 1, types);
  os << "      </Cells>\n    </Piece>\n  </UnstructuredGrid>\n</VTKFile>\n";
  return os.str();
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
