// SPDX-License-Identifier: MIT
// The PNG writer (decoded back with zlib), thumbnails and pixel hashes.
#include "firmware_app/app/image.h"

#include <gtest/gtest.h>
#include <zlib.h>

#include <filesystem>
#include <fstream>
#include <iterator>
#include <vector>

#include "tests/support/result_assert.h"

namespace sketchmo::kiosk {
namespace {

std::uint32_t Be32(const std::uint8_t* p) {
  return (std::uint32_t{p[0]} << 24) | (std::uint32_t{p[1]} << 16) | (std::uint32_t{p[2]} << 8) |
         p[3];
}

TEST(KioskPng, DecodesBackToThePixels) {
  const int w = 7, h = 5;
  std::vector<std::uint8_t> px(w * h * 4);
  for (std::size_t i = 0; i < px.size(); ++i) px[i] = static_cast<std::uint8_t>(i * 37 + 11);
  const raster::Canvas c{px.data(), w, h, w * 4};
  const std::string path = (std::filesystem::path(testing::TempDir()) / "t.png").string();
  ASSERT_TRUE(IsOk(WritePng(c, path)));
  std::ifstream in(path, std::ios::binary);
  const std::vector<std::uint8_t> f((std::istreambuf_iterator<char>(in)), {});
  ASSERT_GT(f.size(), 8u + 25u);
  EXPECT_EQ(f[0], 0x89);
  EXPECT_EQ(std::string(f.begin() + 1, f.begin() + 4), "PNG");
  // Walk the chunks, checking CRCs, collecting IDAT.
  std::size_t at = 8;
  std::vector<std::uint8_t> idat;
  std::vector<std::string> types;
  while (at + 12 <= f.size()) {
    const std::uint32_t len = Be32(&f[at]);
    const std::string type(f.begin() + static_cast<long>(at) + 4,
                           f.begin() + static_cast<long>(at) + 8);
    types.push_back(type);
    const uLong crc = crc32(0L, &f[at + 4], len + 4);
    EXPECT_EQ(crc, Be32(&f[at + 8 + len])) << type;
    if (type == "IHDR") {
      EXPECT_EQ(Be32(&f[at + 8]), 7u);
      EXPECT_EQ(Be32(&f[at + 12]), 5u);
      EXPECT_EQ(f[at + 16], 8);  // bit depth
      EXPECT_EQ(f[at + 17], 6);  // RGBA
    }
    if (type == "IDAT")
      idat.insert(idat.end(), f.begin() + static_cast<long>(at) + 8,
                  f.begin() + static_cast<long>(at + 8 + len));
    at += 12 + len;
  }
  EXPECT_EQ(types, (std::vector<std::string>{"IHDR", "IDAT", "IEND"}));
  std::vector<std::uint8_t> raw(h * (w * 4 + 1));
  uLongf raw_size = raw.size();
  ASSERT_EQ(uncompress(raw.data(), &raw_size, idat.data(), idat.size()), Z_OK);
  ASSERT_EQ(raw_size, raw.size());
  for (int y = 0; y < h; ++y) {
    EXPECT_EQ(raw[y * (w * 4 + 1)], 0);  // filter: none
    for (int i = 0; i < w * 4; ++i) ASSERT_EQ(raw[y * (w * 4 + 1) + 1 + i], px[y * w * 4 + i]);
  }
}

TEST(KioskPng, ReportsAnUnwritablePath) {
  std::vector<std::uint8_t> px(16, 0);
  const raster::Canvas c{px.data(), 2, 2, 8};
  const Status written = WritePng(c, "/no/such/dir/x.png");
  EXPECT_FALSE(written.ok());
  EXPECT_NE(written.error.find("/no/such/dir/x.png"), std::string::npos);
}

TEST(KioskThumbnail, DistanceIsTheMeanLumaDifference) {
  const int w = 64, h = 36;
  std::vector<std::uint8_t> a(w * h * 4, 0), b(w * h * 4, 0);
  for (std::size_t i = 0; i < b.size(); i += 4) b[i] = b[i + 1] = b[i + 2] = 10;
  const raster::Canvas ca{a.data(), w, h, w * 4}, cb{b.data(), w, h, w * 4};
  const std::string ta = LumaThumbnail(ca), tb = LumaThumbnail(cb);
  EXPECT_EQ(ta.size(), static_cast<std::size_t>(kThumbWidth * kThumbHeight * 2));
  EXPECT_NEAR(ThumbnailDistance(ta, ta), 0, 1e-12);
  EXPECT_NEAR(ThumbnailDistance(ta, tb), 10, 1e-9);
  EXPECT_LT(ThumbnailDistance(ta, "zz"), 0);
  std::string bad = ta;
  bad[1] = 'x';
  EXPECT_LT(ThumbnailDistance(bad, ta), 0);
  EXPECT_NE(PixelHash(ca), PixelHash(cb));
  EXPECT_EQ(PixelHash(ca).size(), 16u);
}

}  // namespace
}  // namespace sketchmo::kiosk
