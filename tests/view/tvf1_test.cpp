// TVF1: what encode_tvf1 writes, read back by the tests' own parser (magic, version, header length, padding,
// offsets at multiples of 8, the bytes of every array).
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "tentacle/view/tvf1.hpp"
#include "view/view_test_util.hpp"

namespace tentacle::test {
namespace {

using view::Dtype;

TEST(Tvf1, RoundTripOfThreeDtypesAndExtraKeys) {
  const std::vector<double> t{0.0, 0.5, 1.25};
  const std::vector<float> pos{1.f, 2.f, 3.f, 4.f, 5.f, 6.f, -7.5f, std::numeric_limits<float>::quiet_NaN(), 9.f,
                               10.f, 11.f, 12.f, 13.f, 14.f, 15.f, 16.f, 17.f, 18.f};
  const std::vector<std::int32_t> idx{-1, 2, 3, 2147483647, -2147483647};
  const std::string b = view::encode_tvf1({{"t", Dtype::kF64, {3}, t.data()},
                                           {"positions", Dtype::kF32, {3, 2, 3}, pos.data()},
                                           {"idx", Dtype::kI32, {5}, idx.data()}},
                                          R"({"type":"frame","step":42})");
  const Tvf v = decode_tvf(b);
  EXPECT_EQ(v.header["type"], "frame");
  EXPECT_EQ(v.header["step"], 42);
  ASSERT_EQ(v.header["arrays"].size(), 3u);
  EXPECT_EQ(v.header["arrays"][0]["name"], "t");
  EXPECT_EQ(v.header["arrays"][0]["dtype"], "f64");
  EXPECT_EQ(v.header["arrays"][1]["dtype"], "f32");
  EXPECT_EQ(v.header["arrays"][1]["shape"], nlohmann::json::array({3, 2, 3}));
  EXPECT_EQ(v.header["arrays"][2]["dtype"], "i32");
  EXPECT_EQ(v.values<double>("t"), t);
  const auto p = v.values<float>("positions");
  ASSERT_EQ(p.size(), pos.size());
  for (std::size_t i = 0; i < p.size(); ++i)
    if (std::isnan(pos[i])) EXPECT_TRUE(std::isnan(p[i]));
    else EXPECT_EQ(p[i], pos[i]) << i;
  EXPECT_EQ(v.values<std::int32_t>("idx"), idx);
  EXPECT_EQ(b.size() % 8, 0u);
}

TEST(Tvf1, EmptyArraysAndNoExtra) {
  const std::string b = view::encode_tvf1({{"series", Dtype::kF32, {0, 4}, nullptr}, {"t", Dtype::kF64, {0}, nullptr}});
  const Tvf v = decode_tvf(b);
  ASSERT_EQ(v.header["arrays"].size(), 2u);
  EXPECT_EQ(v.header["arrays"][0]["shape"], nlohmann::json::array({0, 4}));
  EXPECT_TRUE(v.values<float>("series").empty());
  EXPECT_EQ(view::encode_tvf1({}).substr(0, 4), "TVF1");
}

TEST(Tvf1, OffsetsStayConsistentWhenTheHeaderGrows) {
  // many arrays: the offsets' digits lengthen the header, the encoder must settle on offsets past it
  std::vector<float> one{3.5f};
  std::vector<view::TvfArray> arrays;
  for (int i = 0; i < 200; ++i) arrays.push_back({"a" + std::to_string(i), Dtype::kF32, {1}, one.data()});
  const Tvf v = decode_tvf(view::encode_tvf1(arrays));
  for (int i = 0; i < 200; ++i) EXPECT_EQ(v.values<float>("a" + std::to_string(i)), one);
}

TEST(Tvf1, ExtraHeaderMustBeAnObjectWithoutArrays) {
  EXPECT_THROW(view::encode_tvf1({}, "[1,2]"), std::invalid_argument);
  EXPECT_THROW(view::encode_tvf1({}, R"({"arrays":[]})"), std::invalid_argument);
}

}  // namespace
}  // namespace tentacle::test
