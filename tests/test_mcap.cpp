// The MCAP output's pieces against facts of their specifications: the NED -> ENU/FLU frame
// conversion on poses worked out by hand, CDR byte layout (alignment, strings), the MCAP
// file's structure (magic, footer, summary offsets, chunk indexes pointing at chunks, CRCs),
// and the run writer's determinism (threaded or not, the same bytes). The npm reader test
// (tests/mcap/check_mcap.mjs) checks whole files with independent implementations.
#include <gtest/gtest.h>
#include <zlib.h>
#include <zstd.h>

#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <nlohmann/json.hpp>

#include "slung/io/cdr.hpp"
#include "slung/io/mcap.hpp"
#include "slung/io/mcap_export.hpp"
#include "slung/io/ros_frames.hpp"

namespace fs = std::filesystem;
using namespace slung;

namespace {

constexpr double kDeg = M_PI / 180;

// The body's forward (x) and left (y) axes in ENU, from the converted attitude.
Vec3 forward(const Quat& q) {
  return q * Vec3::UnitX();
}
Vec3 left(const Quat& q) {
  return q * Vec3::UnitY();
}

void expect_near(const Vec3& a, const Vec3& b, double tol = 1e-12) {
  EXPECT_NEAR((a - b).norm(), 0.0, tol)
      << "got " << a.transpose() << ", expected " << b.transpose();
}

}  // namespace

TEST(RosFrames, PositionsSwapNorthEastAndFlipDown) {
  // NED (10, 20, -5): 10 m north, 20 m east, 5 m up -> ENU (20, 10, 5).
  expect_near(io::ros::ned_to_enu({10, 20, -5}), {20, 10, 5});
  // A body rate about FRD y (pitch up) is about FLU -y.
  expect_near(io::ros::frd_to_flu({0.1, 0.2, 0.3}), {0.1, -0.2, -0.3});
}

TEST(RosFrames, YawNinetyDegreesNoseEastIsTheIdentityInEnu) {
  const Quat q = io::ros::euler_ned_to_enu_flu(0, 0, 90 * kDeg);
  EXPECT_NEAR(std::abs(q.w()), 1.0, 1e-12);
  expect_near(forward(q), {1, 0, 0});  // east
  expect_near(left(q), {0, 1, 0});     // north
}

TEST(RosFrames, NoseNorthIsYawNinetyInEnu) {
  const Quat q = io::ros::euler_ned_to_enu_flu(0, 0, 0);
  expect_near(forward(q), {0, 1, 0});  // north is ENU y
  expect_near(left(q), {-1, 0, 0});    // west
  EXPECT_NEAR(q.w(), std::cos(M_PI / 4), 1e-12);
  EXPECT_NEAR(q.z(), std::sin(M_PI / 4), 1e-12);
}

TEST(RosFrames, PitchUpAndRollRightWingDown) {
  // Pitch +30 deg (nose up), heading north: the nose points north and up.
  Quat q = io::ros::euler_ned_to_enu_flu(0, 30 * kDeg, 0);
  expect_near(forward(q), {0, std::cos(30 * kDeg), std::sin(30 * kDeg)});
  // Roll +30 deg (right wing down), heading north: the right wing points east and down, so
  // the left wing points west and up.
  q = io::ros::euler_ned_to_enu_flu(30 * kDeg, 0, 0);
  expect_near(left(q), {-std::cos(30 * kDeg), 0, std::sin(30 * kDeg)});
  expect_near(forward(q), {0, 1, 0});
  EXPECT_GE(q.w(), 0.0);
}

TEST(RosFrames, EulerAnglesBecomeRollMinusPitchAndNinetyMinusYaw) {
  // NED/FRD (roll, pitch, yaw) is ENU/FLU (roll, -pitch, 90 deg - yaw): heading is measured
  // from north towards east in NED and from east towards north in ENU; nose-up pitch is
  // positive about FRD's right axis and negative about FLU's left axis; right-wing-down roll is
  // positive about the forward axis in both.
  for (const double r : {-40.0, 0.0, 7.0, 33.0})
    for (const double p : {-60.0, -5.0, 0.0, 25.0, 80.0})
      for (const double y : {-170.0, -90.0, 0.0, 12.0, 135.0}) {
        const Quat q = io::ros::euler_ned_to_enu_flu(r * kDeg, p * kDeg, y * kDeg);
        const Mat3 expected = rotation_zyx(r * kDeg, -p * kDeg, (90 - y) * kDeg);
        EXPECT_LT((q.toRotationMatrix() - expected).norm(), 1e-12) << r << " " << p << " " << y;
        EXPECT_GE(q.w(), 0.0);
      }
}

TEST(Cdr, StringsCountTheirNulAndDoublesAlignToEight) {
  std::vector<std::uint8_t> b;
  io::cdr::Writer w(b);
  w.i32(7);       // offset 0 (after the 4-byte encapsulation header)
  w.u32(5);       // 4
  w.str("uav1");  // length 5 at 8, bytes at 12..16
  w.f64(1.5);     // aligned to 24
  ASSERT_EQ(b.size(), 4u + 24u + 8u);
  EXPECT_EQ(b[0], 0x00);
  EXPECT_EQ(b[1], 0x01);   // CDR_LE
  EXPECT_EQ(b[4 + 8], 5);  // "uav1" + NUL
  EXPECT_EQ(std::memcmp(&b[4 + 12], "uav1\0", 5), 0);
  for (int i = 17; i < 24; ++i) EXPECT_EQ(b[4 + static_cast<std::size_t>(i)], 0) << i;
  double v = 0;
  std::memcpy(&v, &b[4 + 24], 8);
  EXPECT_EQ(v, 1.5);
}

namespace {

std::uint64_t u64_at(const std::string& f, std::size_t at) {
  std::uint64_t v = 0;
  for (int i = 7; i >= 0; --i)
    v = (v << 8) | static_cast<unsigned char>(f[at + static_cast<std::size_t>(i)]);
  return v;
}
std::uint32_t u32_at(const std::string& f, std::size_t at) {
  return static_cast<std::uint32_t>(u64_at(f + std::string(8, '\0'), at) & 0xFFFFFFFFu);
}

std::string small_file(io::mcap::Compression c) {
  std::string out;
  io::mcap::WriterOptions o;
  o.compression = c;
  o.chunk_size = 256;  // several chunks
  o.library = "test";
  io::mcap::Writer w([&out](const std::uint8_t* d,
                            std::size_t n) { out.append(reinterpret_cast<const char*>(d), n); },
                     o);
  const auto s = w.add_schema("S", "jsonschema", "{}");
  const auto a = w.add_channel(s, "/a", "json");
  const auto b = w.add_channel(s, "/b", "json");
  for (int i = 0; i < 40; ++i) {
    w.write_message(a, static_cast<std::uint64_t>(i) * 1000, "{\"v\":" + std::to_string(i) + "}");
    if (i % 2 == 0) w.write_message(b, static_cast<std::uint64_t>(i) * 1000 + 1, "{}");
  }
  w.add_attachment("x.txt", "text/plain", "hello");
  w.add_metadata("m", {{"k", "v"}});
  w.finish();
  EXPECT_EQ(w.message_count(), 60u);
  return out;
}

}  // namespace

TEST(McapWriter, FooterSummaryAndChunkIndexesPointWhereTheSpecificationSays) {
  for (const auto c : {io::mcap::Compression::kNone, io::mcap::Compression::kZstd}) {
    const std::string f = small_file(c);
    const std::string magic("\x89MCAP0\r\n", 8);
    ASSERT_EQ(f.substr(0, 8), magic);
    ASSERT_EQ(f.substr(f.size() - 8), magic);
    // Footer: opcode 0x02, length 20, summary_start, summary_offset_start, summary_crc.
    const std::size_t footer = f.size() - 8 - 29;
    ASSERT_EQ(static_cast<unsigned char>(f[footer]), 0x02);
    EXPECT_EQ(u64_at(f, footer + 1), 20u);
    const std::uint64_t summary_start = u64_at(f, footer + 9);
    const std::uint64_t offsets_start = u64_at(f, footer + 17);
    ASSERT_GT(summary_start, 0u);
    ASSERT_GT(offsets_start, summary_start);
    // The summary CRC covers the summary through the footer's summary_offset_start field.
    const auto* p = reinterpret_cast<const Bytef*>(f.data());
    const uLong crc = crc32(0, p + summary_start, static_cast<uInt>(footer + 25 - summary_start));
    EXPECT_EQ(u32_at(f, footer + 25), static_cast<std::uint32_t>(crc));
    // The record before the summary is data end, whose CRC covers every byte before it.
    const std::size_t data_end = summary_start - 13;
    ASSERT_EQ(static_cast<unsigned char>(f[data_end]), 0x0F);
    EXPECT_EQ(u32_at(f, data_end + 9),
              static_cast<std::uint32_t>(crc32(0, p, static_cast<uInt>(data_end))));
    // Summary offsets: each group's first record has the group's opcode; the chunk indexes
    // point at chunk records whose payload decompresses to its size and CRC.
    int chunks = 0;
    for (std::size_t at = offsets_start; at < footer;) {
      ASSERT_EQ(static_cast<unsigned char>(f[at]), 0x0E);
      const auto op = static_cast<unsigned char>(f[at + 9]);
      const std::uint64_t start = u64_at(f, at + 10), len = u64_at(f, at + 18);
      EXPECT_EQ(static_cast<unsigned char>(f[start]), op);
      if (op == 0x08) {
        for (std::size_t ci = start; ci < start + len; ci += 9 + u64_at(f, ci + 1)) {
          ASSERT_EQ(static_cast<unsigned char>(f[ci]), 0x08);
          const std::uint64_t chunk_at = u64_at(f, ci + 9 + 16);
          ASSERT_EQ(static_cast<unsigned char>(f[chunk_at]), 0x06);
          const std::uint64_t usize = u64_at(f, chunk_at + 9 + 16);
          const std::uint32_t ucrc = u32_at(f, chunk_at + 9 + 24);
          const std::uint32_t clen = u32_at(f, chunk_at + 9 + 28);
          const std::string comp = f.substr(chunk_at + 9 + 32, clen);
          const std::size_t rec_at = chunk_at + 9 + 32 + clen;
          const std::uint64_t rlen = u64_at(f, rec_at);
          std::string raw = f.substr(rec_at + 8, rlen);
          if (comp == "zstd") {
            std::string d(usize, '\0');
            ASSERT_EQ(ZSTD_decompress(d.data(), d.size(), raw.data(), raw.size()), usize);
            raw = d;
          }
          ASSERT_EQ(raw.size(), usize);
          EXPECT_EQ(
              crc32(0, reinterpret_cast<const Bytef*>(raw.data()), static_cast<uInt>(raw.size())),
              ucrc);
          ++chunks;
        }
      }
      at += 9 + u64_at(f, at + 1);
    }
    EXPECT_GT(chunks, 2);
  }
}

namespace {

std::string read_all(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), {}};
}

}  // namespace

TEST(McapRunWriter, ThreadedAndUnthreadedWritersGiveTheSameBytes) {
  const fs::path dir = fs::path(SLUNG_TEST_TMP) / "mcap_writer";
  fs::remove_all(dir);
  fs::create_directories(dir);
  const std::vector<std::string> cols = {"t",
                                         "uav1.p.x",
                                         "uav1.p.y",
                                         "uav1.p.z",
                                         "uav1.att.roll",
                                         "uav1.att.pitch",
                                         "uav1.att.yaw",
                                         "cable1.tension",
                                         "cable1.a.x",
                                         "cable1.a.y",
                                         "cable1.a.z",
                                         "cable1.b.x",
                                         "cable1.b.y",
                                         "cable1.b.z",
                                         "energy"};
  const nlohmann::json summary = {
      {"bodies", {{"uav1", {{"mass_kg", 2}, {"kind", "multirotor"}}}, {"load", {{"mass_kg", 1}}}}},
      {"events", {{{"t", 0.5}, {"kind", "mode"}, {"what", "x"}}}}};
  std::vector<std::string> files;
  for (const bool threaded : {false, true}) {
    const fs::path out = dir / (threaded ? "threaded.mcap" : "plain.mcap");
    io::McapRunWriter w(cols, summary, out, {}, threaded);
    std::vector<double> row(cols.size());
    for (int r = 0; r < 5000; ++r) {
      for (std::size_t i = 0; i < row.size(); ++i) row[i] = 0.01 * r + static_cast<double>(i);
      row[0] = 0.01 * r;
      w.add_row(row.data());
    }
    const auto st = w.finish(summary, summary.dump(), "");
    // 5000 rows x (pose, wrench, tf, scene, /log/uav1, /log/cable1, /log/run) + static scene +
    // one event on two channels.
    EXPECT_EQ(st.messages, 5000u * 7u + 1u + 2u);
    EXPECT_FALSE(fs::exists(out.string() + ".tmp"));
    files.push_back(read_all(out));
  }
  EXPECT_EQ(files[0], files[1]);
}

TEST(McapRunWriter, UnfinishedWriterLeavesNothing) {
  const fs::path dir = fs::path(SLUNG_TEST_TMP) / "mcap_unfinished";
  fs::remove_all(dir);
  fs::create_directories(dir);
  const fs::path out = dir / "run.mcap";
  {
    io::McapRunWriter w({"t", "x"}, nlohmann::json::object(), out, {}, true);
    const double row[2] = {0, 1};
    w.add_row(row);
  }  // destroyed without finish (a run that threw)
  EXPECT_FALSE(fs::exists(out));
  EXPECT_FALSE(fs::exists(out.string() + ".tmp"));
  EXPECT_THROW(io::McapRunWriter({"x"}, nlohmann::json::object(), out, {}, false),
               std::invalid_argument);
  EXPECT_FALSE(fs::exists(out.string() + ".tmp"));
}
