// bench_make_clouds: writes the fixed inputs of the load-time benchmarks (docs/performance.md).
//
//   bench_make_clouds [DIR] [--sizes 1m,10m] [--force]
//
// DIR defaults to /tmp/pcan-bench (never the source tree). For every size N it writes
//   room-N-binary.ply   binary_little_endian, x y z nx ny nz (float) red green blue (uchar)
//   room-N-ascii.ply    the same cloud as ascii
//   room-N.las          LAS 1.4 format 7 (x y z, intensity, 16-bit colour) by our writer
//   room-N.pcd          binary PCD (x y z rgb normal_x normal_y normal_z intensity) by our writer
//   room-N.xyz          "x y z r g b nx ny nz" text lines, coordinates to 6 decimals, as CloudCompare
//                       exports ASCII
//   room-N.pts          Leica PTS: the count, then "x y z i r g b", i in -2048..2047
//   room-N.e57          one gridded scan (rowIndex/columnIndex), single-precision cartesian and
//                       intensity, 8-bit colour, posed 30 degrees about z; written from the standard by
//                       tests/support/e57_builder (CloudCompare 2.11 from Debian has no E57 plugin)
// and once
//   room-1m.ptx         one scan of 1000 columns x 1000 rows, "x y z i r g b" lines, with invalid
//                       "0 0 0 0.5 0 0 0" pixels where the beam leaves through a skylight or drops out.
//
// The scene is a simulated terrestrial scan of a furnished room (8 x 6 x 3 m walls, floor tiles, a
// table, a cabinet, a pillar, a lamp): one scanner in the room sweeps columns (azimuth) and, in each
// column, rows (elevation), so consecutive points are neighbours on a surface, in the order a
// scanner emits them. Positions and normals are rounded to 6 significant digits, as printf's %g
// (and so Open3D and CloudCompare) write them, so the ascii files look like real ones (about 65
// bytes a line); the binary files hold the same values. Everything is
// derived from a fixed seed through a hash of (column, row), so the files are identical on every
// machine and with any number of threads. Existing files are kept unless --force is given.
#include <tbb/parallel_for.h>

#include <algorithm>
#include <array>
#include <bit>
#include <charconv>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <iostream>
#include <limits>
#include <string>
#include <vector>

#include "core/dataset.h"
#include "core/point_cloud.h"
#include "io/dataset_io.h"
#include "io/ply/ply_writer.h"
#include "support/e57_builder.h"

namespace {

constexpr std::uint64_t kSeed = 0x5eed'2024'0001ULL;
constexpr double kPi = 3.14159265358979323846;

// ---- deterministic randomness --------------------------------------------------------------------

std::uint64_t splitmix(std::uint64_t x) {
  x += 0x9e3779b97f4a7c15ULL;
  x = (x ^ (x >> 30)) * 0xbf58476d1ce4e5b9ULL;
  x = (x ^ (x >> 27)) * 0x94d049bb133111ebULL;
  return x ^ (x >> 31);
}

struct Rng {  // splitmix64 stream; std:: distributions differ between standard libraries
  std::uint64_t state;
  double uniform() { return static_cast<double>((state = splitmix(state)) >> 11) * 0x1.0p-53; }  // [0,1)
  double symmetric() { return uniform() + uniform() - 1.0; }  // triangular in (-1,1)
};

Rng rayRng(std::uint64_t salt, std::uint64_t col, std::uint64_t row) {
  return Rng{splitmix(kSeed ^ splitmix(salt ^ splitmix(col * 0x100000001b3ULL + row)))};
}

// ---- the scene --------------------------------------------------------------------------------

struct V3 {
  double x, y, z;
};
V3 operator+(V3 a, V3 b) { return {a.x + b.x, a.y + b.y, a.z + b.z}; }
V3 operator-(V3 a, V3 b) { return {a.x - b.x, a.y - b.y, a.z - b.z}; }
V3 operator*(double s, V3 a) { return {s * a.x, s * a.y, s * a.z}; }
double dot(V3 a, V3 b) { return a.x * b.x + a.y * b.y + a.z * b.z; }
V3 normalised(V3 a) { return (1.0 / std::sqrt(dot(a, a))) * a; }

struct Hit {
  double t = std::numeric_limits<double>::infinity();
  V3 normal{0, 0, 1};
  int material = 0;
};

enum Material { Wall, Floor, Ceiling, Wood, Cabinet, Pillar, Lamp, Sky };

struct Box {
  V3 lo, hi;
  int material;
};

// Inside of the room walls: the ray always leaves the box, at the face it reaches first.
void hitRoomInside(V3 o, V3 d, const Box& room, Hit& best) {
  const double lo[3] = {room.lo.x, room.lo.y, room.lo.z}, hi[3] = {room.hi.x, room.hi.y, room.hi.z};
  const double oo[3] = {o.x, o.y, o.z}, dd[3] = {d.x, d.y, d.z};
  for (int a = 0; a < 3; ++a) {
    if (dd[a] == 0) continue;
    const double plane = dd[a] > 0 ? hi[a] : lo[a];
    const double t = (plane - oo[a]) / dd[a];
    if (t > 0 && t < best.t) {
      best.t = t;
      double n[3] = {0, 0, 0};
      n[a] = dd[a] > 0 ? -1 : 1;
      best.normal = {n[0], n[1], n[2]};
      best.material = a == 2 ? (dd[a] > 0 ? Ceiling : Floor) : Wall;
    }
  }
}

// Outside of a solid box (slab method).
void hitBox(V3 o, V3 d, const Box& b, Hit& best) {
  const double lo[3] = {b.lo.x, b.lo.y, b.lo.z}, hi[3] = {b.hi.x, b.hi.y, b.hi.z};
  const double oo[3] = {o.x, o.y, o.z}, dd[3] = {d.x, d.y, d.z};
  double tNear = -std::numeric_limits<double>::infinity(), tFar = std::numeric_limits<double>::infinity();
  int axis = 0;
  for (int a = 0; a < 3; ++a) {
    if (dd[a] == 0) {
      if (oo[a] < lo[a] || oo[a] > hi[a]) return;
      continue;
    }
    double t0 = (lo[a] - oo[a]) / dd[a], t1 = (hi[a] - oo[a]) / dd[a];
    if (t0 > t1) std::swap(t0, t1);
    if (t0 > tNear) {
      tNear = t0;
      axis = a;
    }
    tFar = std::min(tFar, t1);
  }
  if (tNear > tFar || tNear <= 0 || tNear >= best.t) return;
  best.t = tNear;
  double n[3] = {0, 0, 0};
  n[axis] = dd[axis] > 0 ? -1 : 1;
  best.normal = {n[0], n[1], n[2]};
  best.material = b.material;
}

void hitCylinderZ(V3 o, V3 d, double cx, double cy, double r, int material, Hit& best) {
  const double ox = o.x - cx, oy = o.y - cy;
  const double a = d.x * d.x + d.y * d.y, b = 2 * (ox * d.x + oy * d.y), c = ox * ox + oy * oy - r * r;
  const double disc = b * b - 4 * a * c;
  if (a == 0 || disc < 0) return;
  const double t = (-b - std::sqrt(disc)) / (2 * a);
  if (t <= 0 || t >= best.t) return;
  const V3 p = o + t * d;
  best.t = t;
  best.normal = normalised({p.x - cx, p.y - cy, 0});
  best.material = material;
}

void hitSphere(V3 o, V3 d, V3 centre, double r, int material, Hit& best) {
  const V3 oc = o - centre;
  const double b = dot(oc, d), c = dot(oc, oc) - r * r, disc = b * b - c;
  if (disc < 0) return;
  const double t = -b - std::sqrt(disc);
  if (t <= 0 || t >= best.t) return;
  best.t = t;
  best.normal = normalised(o + t * d - centre);
  best.material = material;
}

const Box kRoom{{-4.0, -3.0, 0.0}, {4.0, 3.0, 3.0}, Wall};
const std::array<Box, 6> kFurniture{{
    {{0.8, 0.5, 0.70}, {2.2, 1.5, 0.76}, Wood},      // table top
    {{0.85, 0.55, 0.0}, {0.93, 0.63, 0.70}, Wood},   // four legs
    {{2.07, 0.55, 0.0}, {2.15, 0.63, 0.70}, Wood},
    {{0.85, 1.37, 0.0}, {0.93, 1.45, 0.70}, Wood},
    {{2.07, 1.37, 0.0}, {2.15, 1.45, 0.70}, Wood},
    {{-3.95, -2.9, 0.0}, {-3.2, -1.0, 2.1}, Cabinet},
}};
const V3 kScanner{0.3, -0.2, 1.55};

Hit castRay(V3 o, V3 d) {
  Hit best;
  hitRoomInside(o, d, kRoom, best);
  for (const auto& b : kFurniture) hitBox(o, d, b, best);
  hitCylinderZ(o, d, -1.6, 1.4, 0.22, Pillar, best);
  hitSphere(o, d, {1.5, 1.0, 0.98}, 0.2, Lamp, best);
  // A skylight in the ceiling: the beam leaves the room and no return comes back.
  if (best.material == Ceiling) {
    const V3 p = o + best.t * d;
    if (p.x > -1.2 && p.x < 0.0 && p.y > -0.6 && p.y < 0.6) best.material = Sky;
  }
  return best;
}

std::array<double, 3> baseColour(int material, V3 p) {
  switch (material) {
    case Floor: {  // 0.5 m tiles, two shades, dark grout
      const double fx = p.x * 2 - std::floor(p.x * 2), fy = p.y * 2 - std::floor(p.y * 2);
      if (fx < 0.02 || fy < 0.02) return {70, 70, 72};
      const bool odd = (static_cast<long>(std::floor(p.x * 2)) + static_cast<long>(std::floor(p.y * 2))) & 1;
      return odd ? std::array<double, 3>{180, 172, 160} : std::array<double, 3>{150, 140, 128};
    }
    case Ceiling: return {235, 235, 230};
    case Wall: return {200 + 20 * std::sin(p.z * 3), 196, 180};
    case Wood: {
      const double grain = 0.5 + 0.5 * std::sin(p.x * 40 + 3 * std::sin(p.y * 7));
      return {120 + 40 * grain, 80 + 25 * grain, 45 + 10 * grain};
    }
    case Cabinet: return {60, 90, 140};
    case Pillar: return {160, 160, 165};
    case Lamp: return {250, 230, 120};
    default: return {0, 0, 0};
  }
}

// One scanner pixel: the hit point in the room frame, its oriented normal, colour and intensity.
struct Sample {
  bool valid;
  V3 position, normal;
  std::array<std::uint8_t, 3> rgb;
  double intensity;
};

// Without `withInvalid` (the PLY clouds) the skylight is glass that returns the beam and nothing drops
// out, so every pixel gives a point.
Sample scanPixel(std::uint32_t col, std::uint32_t row, std::uint32_t cols, std::uint32_t rows, bool withInvalid) {
  Rng rng = rayRng(withInvalid ? 2 : 1, col, row);
  constexpr double kMinElevation = -62.0 * kPi / 180, kMaxElevation = 88.0 * kPi / 180;
  const double azimuth = 2 * kPi * (col + 0.5) / cols;
  const double elevation = kMinElevation + (kMaxElevation - kMinElevation) * (row + 0.5) / rows;
  const V3 d{std::cos(elevation) * std::cos(azimuth), std::cos(elevation) * std::sin(azimuth), std::sin(elevation)};
  const Hit hit = castRay(kScanner, d);
  Sample s{};
  const bool dropOut = rng.uniform() < 0.002;
  if (withInvalid && (hit.material == Sky || dropOut)) return s;  // no return, or a drop-out
  const double range = hit.t + 0.002 * rng.symmetric();         // about 2 mm of range noise
  s.valid = true;
  s.position = kScanner + range * d;
  V3 n = hit.normal;
  n = normalised(n + V3{0.02 * rng.symmetric(), 0.02 * rng.symmetric(), 0.02 * rng.symmetric()});
  if (dot(n, d) > 0) n = -1.0 * n;
  s.normal = n;
  const double incidence = std::abs(dot(n, d));
  const auto base = baseColour(hit.material == Sky ? Ceiling : hit.material, s.position);
  for (int c = 0; c < 3; ++c) {
    const double v = base[static_cast<std::size_t>(c)] * (0.75 + 0.25 * incidence) + 6 * rng.symmetric();
    s.rgb[static_cast<std::size_t>(c)] = static_cast<std::uint8_t>(std::clamp(std::lround(v), 0L, 255L));
  }
  s.intensity = std::clamp(0.25 + 0.6 * incidence / (1 + 0.05 * range) + 0.02 * rng.symmetric(), 0.0, 1.0);
  return s;
}

// The value printf("%g") writes (6 significant digits): rply, the PLY library of Open3D and
// CloudCompare, writes ascii floats this way.
float asPrintedG(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%g", v);
  return std::strtof(buf, nullptr);
}

// ---- grids --------------------------------------------------------------------------------------

struct Grid {
  std::uint32_t cols, rows;
};

// About 1.6 columns per row, like a panoramic scan; cols * rows == points exactly.
Grid gridFor(std::uint64_t points) {
  auto rows = static_cast<std::uint64_t>(std::sqrt(static_cast<double>(points) / 1.6));
  while (rows > 1 && points % rows != 0) --rows;
  rows = std::max<std::uint64_t>(rows, 1);
  return {static_cast<std::uint32_t>(points / rows), static_cast<std::uint32_t>(rows)};
}

// ---- PLY ----------------------------------------------------------------------------------------

// Every ray of the closed room hits a surface, so the PLY holds exactly cols * rows points in scan order.
// The PLY files have no intensity (as Open3D writes them); the other formats get it in `intensity`.
pcan::core::PointCloud makeRoomCloud(Grid g, pcan::core::Array<float>* intensity = nullptr) {
  pcan::core::PointCloud cloud;
  const std::size_t n = std::size_t{g.cols} * g.rows;
  cloud.positions.resize(n);
  cloud.normals.resize(n);
  cloud.colours.resize(n);
  if (intensity) intensity->resize(n);
  tbb::parallel_for(std::uint32_t{0}, g.cols, [&](std::uint32_t col) {
    for (std::uint32_t row = 0; row < g.rows; ++row) {
      const Sample s = scanPixel(col, row, g.cols, g.rows, false);
      const std::size_t i = std::size_t{col} * g.rows + row;
      cloud.positions[i] = {asPrintedG(s.position.x), asPrintedG(s.position.y), asPrintedG(s.position.z)};
      cloud.normals[i] = {asPrintedG(s.normal.x), asPrintedG(s.normal.y), asPrintedG(s.normal.z)};
      cloud.colours[i] = {s.rgb[0], s.rgb[1], s.rgb[2]};
      if (intensity) (*intensity)[i] = static_cast<float>(s.intensity);
    }
  });
  return cloud;
}

// ---- PTX ----------------------------------------------------------------------------------------

template <typename T>
void appendNumber(std::string& out, T v) {
  char buf[64];
  auto r = std::to_chars(buf, buf + sizeof buf, v);
  out.append(buf, r.ptr);
}
void appendFixed(std::string& out, double v, int digits) {
  char buf[64];
  auto r = std::to_chars(buf, buf + sizeof buf, v, std::chars_format::fixed, digits);
  out.append(buf, r.ptr);
}

bool writeWhole(const std::string& path, const std::string& bytes) {
  const std::string tmp = path + ".tmp";
  std::FILE* f = std::fopen(tmp.c_str(), "wb");
  if (!f) return false;
  const bool ok = std::fwrite(bytes.data(), 1, bytes.size(), f) == bytes.size();
  if (std::fclose(f) != 0 || !ok) return false;
  std::filesystem::rename(tmp, path);
  return true;
}

// ---- XYZ, PTS -----------------------------------------------------------------------------------

// Leica's PTS intensity: -2048..2047 from the scanner's [0, 1].
int leicaIntensity(float v) { return static_cast<int>(std::lround(v * 4095.0)) - 2048; }

// xyz: "x y z r g b nx ny nz"; pts: the count line, then "x y z i r g b".
bool writeText(const std::string& path, const pcan::core::PointCloud& cloud, const pcan::core::Array<float>& intensity,
               bool pts) {
  const std::size_t n = cloud.pointCount();
  std::string out;
  out.reserve(n * (pts ? 52 : 76) + 64);
  if (pts) {
    appendNumber(out, n);
    out += '\n';
  }
  for (std::size_t i = 0; i < n; ++i) {
    const pcan::core::Vec3f& p = cloud.positions[i];
    for (float v : {p.x, p.y, p.z}) {
      appendFixed(out, v, 6);
      out += ' ';
    }
    if (pts) {
      appendNumber(out, leicaIntensity(intensity[i]));
      out += ' ';
    }
    const pcan::core::Rgb8 c = cloud.colours[i];
    for (unsigned v : {c.r, c.g, c.b}) {
      appendNumber(out, v);
      out += ' ';
    }
    if (!pts) {
      const pcan::core::Vec3f& normal = cloud.normals[i];
      for (float v : {normal.x, normal.y, normal.z}) {
        appendFixed(out, v, 6);
        out += ' ';
      }
    }
    out.back() = '\n';
  }
  return writeWhole(path, out);
}

// ---- E57 ----------------------------------------------------------------------------------------

// One gridded scan in the scanner's column-major order, posed as a registration would place it.
bool writeE57(const std::string& path, const pcan::core::PointCloud& cloud, const pcan::core::Array<float>& intensity,
              Grid g) {
  using pcan::test::put;
  pcan::test::BitWriter rows, cols;
  std::string x, y, z, in, r, gr, b;
  const std::size_t n = cloud.pointCount();
  for (std::string* s : {&x, &y, &z, &in}) s->reserve(4 * n);
  for (std::string* s : {&r, &gr, &b}) s->reserve(n);
  const int rowBits = static_cast<int>(std::bit_width(g.rows - 1)), colBits = static_cast<int>(std::bit_width(g.cols - 1));
  for (std::size_t i = 0; i < n; ++i) {
    put<float>(x, cloud.positions[i].x);
    put<float>(y, cloud.positions[i].y);
    put<float>(z, cloud.positions[i].z);
    put<float>(in, intensity[i]);
    r.push_back(static_cast<char>(cloud.colours[i].r));
    gr.push_back(static_cast<char>(cloud.colours[i].g));
    b.push_back(static_cast<char>(cloud.colours[i].b));
    rows.add(i % g.rows, rowBits);
    cols.add(i / g.rows, colBits);
  }
  pcan::test::E57Builder::ScanData scan;
  const std::string colour = "type=\"Integer\" minimum=\"0\" maximum=\"255\"/>";
  scan.prototypeXml = "<cartesianX type=\"Float\" precision=\"single\"/><cartesianY type=\"Float\" precision=\"single\"/>"
                      "<cartesianZ type=\"Float\" precision=\"single\"/><intensity type=\"Float\" precision=\"single\"/>"
                      "<colorRed " + colour + "<colorGreen " + colour + "<colorBlue " + colour +
                      "<rowIndex type=\"Integer\" minimum=\"0\" maximum=\"" + std::to_string(g.rows - 1) +
                      "\"/><columnIndex type=\"Integer\" minimum=\"0\" maximum=\"" + std::to_string(g.cols - 1) + "\"/>";
  scan.extraXml =  // 30 degrees about z, then 12.5 m, -4.25 m, 0.2 m away
      "<pose type=\"Structure\"><rotation type=\"Structure\"><w type=\"Float\">0.96592582628906831</w>"
      "<x type=\"Float\">0</x><y type=\"Float\">0</y><z type=\"Float\">0.25881904510252074</z></rotation>"
      "<translation type=\"Structure\"><x type=\"Float\">12.5</x><y type=\"Float\">-4.25</y>"
      "<z type=\"Float\">0.2</z></translation></pose>";
  scan.bytestreams = {x, y, z, in, r, gr, b, rows.bytes(), cols.bytes()};
  scan.records = n;
  pcan::test::E57Builder e57;
  e57.packetBytes = 7000;  // 9 streams: packets under 64 KiB, as libE57Format writes them
  e57.add(std::move(scan));
  return writeWhole(path, e57.bytes());
}

bool writePtx(const std::string& path, Grid g) {
  // The scan sits in the room frame, which the registration places 30 degrees about z and a few
  // metres away from the project origin, as in a real multi-scan project.
  const double a = 30.0 * kPi / 180, c = std::cos(a), s = std::sin(a);
  const double rot[3][3] = {{c, -s, 0}, {s, c, 0}, {0, 0, 1}};
  const V3 shift{12.5, -4.25, 0.2};
  const V3 position{rot[0][0] * kScanner.x + rot[0][1] * kScanner.y + shift.x,
                    rot[1][0] * kScanner.x + rot[1][1] * kScanner.y + shift.y, kScanner.z + shift.z};
  std::string out;
  out.reserve(std::size_t{g.cols} * g.rows * 56 + 1024);
  appendNumber(out, g.cols);
  out += '\n';
  appendNumber(out, g.rows);
  out += '\n';
  auto line = [&](std::initializer_list<double> values, int digits) {
    bool first = true;
    for (double v : values) {
      if (!first) out += ' ';
      first = false;
      appendFixed(out, v, digits);
    }
    out += '\n';
  };
  line({position.x, position.y, position.z}, 6);
  for (int axis = 0; axis < 3; ++axis) line({rot[0][axis], rot[1][axis], rot[2][axis]}, 6);  // scanner axes
  // Matrix, transposed: its columns one per line, the translation (scanner position) last.
  for (int col = 0; col < 3; ++col) line({rot[0][col], rot[1][col], rot[2][col], 0.0}, 6);
  line({position.x, position.y, position.z, 1.0}, 6);
  std::size_t invalid = 0;
  for (std::uint32_t col = 0; col < g.cols; ++col) {
    for (std::uint32_t row = 0; row < g.rows; ++row) {
      const Sample p = scanPixel(col, row, g.cols, g.rows, true);
      if (!p.valid) {
        out += "0 0 0 0.5 0 0 0\n";
        ++invalid;
        continue;
      }
      // Scanner frame: offsets from the scanner, in its own axes (identity in the room frame).
      appendFixed(out, p.position.x - kScanner.x, 6);
      out += ' ';
      appendFixed(out, p.position.y - kScanner.y, 6);
      out += ' ';
      appendFixed(out, p.position.z - kScanner.z, 6);
      out += ' ';
      appendFixed(out, p.intensity, 6);
      for (auto v : p.rgb) {
        out += ' ';
        appendNumber(out, static_cast<unsigned>(v));
      }
      out += '\n';
    }
  }
  if (!writeWhole(path, out)) return false;
  std::cout << "  " << invalid << " invalid pixels\n";
  return true;
}

std::uint64_t parseSize(const std::string& text) {
  std::uint64_t n = 0;
  std::size_t k = 0;
  while (k < text.size() && text[k] >= '0' && text[k] <= '9') n = n * 10 + static_cast<std::uint64_t>(text[k++] - '0');
  const std::string suffix = text.substr(k);
  if (suffix == "k") return n * 1000;
  if (suffix == "m") return n * 1000000;
  return suffix.empty() ? n : 0;
}

}  // namespace

int main(int argc, char** argv) {
  std::string dir = "/tmp/pcan-bench";
  std::string sizes = "1m,10m";
  bool force = false;
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    if (arg == "--force") {
      force = true;
    } else if (arg == "--sizes" && i + 1 < argc) {
      sizes = argv[++i];
    } else if (arg == "-h" || arg == "--help" || (!arg.empty() && arg[0] == '-')) {
      std::cerr << "usage: bench_make_clouds [DIR] [--sizes 1m,10m] [--force]   (DIR: /tmp/pcan-bench)\n";
      return arg == "-h" || arg == "--help" ? 0 : 2;
    } else {
      dir = arg;
    }
  }
  std::filesystem::create_directories(dir);
  using Clock = std::chrono::steady_clock;
  auto done = [](const std::string& path, Clock::time_point start) {
    std::cout << "wrote " << path << " (" << std::filesystem::file_size(path) << " bytes, "
              << std::chrono::duration<double>(Clock::now() - start).count() << " s)\n";
  };

  std::size_t from = 0;
  while (from <= sizes.size()) {
    const std::size_t comma = std::min(sizes.find(',', from), sizes.size());
    const std::string label = sizes.substr(from, comma - from);
    from = comma + 1;
    const std::uint64_t points = parseSize(label);
    if (points == 0) {
      std::cerr << "bench_make_clouds: bad size '" << label << "' (use e.g. 100k, 1m, 10m)\n";
      return 2;
    }
    const std::string stem = dir + "/room-" + label;
    const std::vector<std::string> outputs{stem + "-binary.ply", stem + "-ascii.ply", stem + ".las", stem + ".pcd",
                                           stem + ".xyz",        stem + ".pts",       stem + ".e57"};
    if (!force && std::all_of(outputs.begin(), outputs.end(), [](const auto& f) { return std::filesystem::exists(f); })) {
      std::cout << "kept " << stem << "-*.ply, .las, .pcd, .xyz, .pts and .e57\n";
      continue;
    }
    const Grid g = gridFor(points);
    auto start = Clock::now();
    pcan::core::Array<float> intensity;
    pcan::core::PointCloud cloud = makeRoomCloud(g, &intensity);
    std::cout << "simulated " << cloud.pointCount() << " points (" << g.cols << " x " << g.rows << ") in "
              << std::chrono::duration<double>(Clock::now() - start).count() << " s\n";
    const std::vector<std::string> comments{"bench_make_clouds: simulated room scan, " + std::to_string(g.cols) +
                                            " columns x " + std::to_string(g.rows) + " rows, fixed seed"};
    for (const std::string& path : outputs) {
      if (!force && std::filesystem::exists(path)) {
        std::cout << "kept " << path << "\n";
        continue;
      }
      start = Clock::now();
      bool ok = true;
      std::string why;
      if (path.ends_with(".ply")) {
        pcan::io::PlyWriteOptions options;
        options.ascii = path.ends_with("-ascii.ply");
        options.comments = comments;
        if (auto st = pcan::io::writePly(path, cloud, options); !st) ok = false, why = st.error().describe();
      } else if (path.ends_with(".las") || path.ends_with(".pcd")) {
        pcan::core::Dataset d;
        d.cloud = cloud;
        d.cloud.intensity = intensity;
        if (auto st = pcan::io::saveDataset(path, d); !st) ok = false, why = st.error().describe();
      } else if (path.ends_with(".e57")) {
        ok = writeE57(path, cloud, intensity, g);
      } else {
        ok = writeText(path, cloud, intensity, path.ends_with(".pts"));
      }
      if (!ok) {
        std::cerr << "bench_make_clouds: cannot write " << path << (why.empty() ? "" : ": " + why) << "\n";
        return 1;
      }
      done(path, start);
    }
  }

  const std::string ptx = dir + "/room-1m.ptx";
  if (!force && std::filesystem::exists(ptx)) {
    std::cout << "kept " << ptx << "\n";
    return 0;
  }
  const auto start = Clock::now();
  if (!writePtx(ptx, {1000, 1000})) {
    std::cerr << "bench_make_clouds: cannot write " << ptx << "\n";
    return 1;
  }
  done(ptx, start);
  return 0;
}
