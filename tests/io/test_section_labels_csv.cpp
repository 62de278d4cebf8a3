#include "shared/io/section_labels_csv.hpp"

#include <gtest/gtest.h>

#include <functional>

#include "shared/core/input_error.hpp"
#include "tests/support/test_support.hpp"

namespace rivermap::io {
namespace {

using test::errorOf;

using SectionLabelsTest = test::TempDirTest;



std::vector<SectionLabel> someLabels() {
  return {{1'700'000'000.0, CoverKind::kOpenSky, false},
          {1'700'000'012.5, CoverKind::kShortCover, true},
          {1'700'000'030.25, CoverKind::kLongCover, false},
          {1'700'000'030.25, CoverKind::kOpenSky, true}};
}

TEST_F(SectionLabelsTest, RoundTrip) {
  const auto labels = someLabels();
  writeSectionLabels(path("labels.csv"), labels);
  const auto read = readSectionLabels(path("labels.csv"));
  ASSERT_EQ(read.size(), labels.size());
  for (std::size_t i = 0; i < read.size(); ++i) {
    EXPECT_DOUBLE_EQ(read[i].stamp_s, labels[i].stamp_s);
    EXPECT_EQ(read[i].cover, labels[i].cover);
    EXPECT_EQ(read[i].monotonous_wall, labels[i].monotonous_wall);
  }
}

TEST_F(SectionLabelsTest, EmptyListAndCrlf) {
  writeSectionLabels(path("empty.csv"), {});
  EXPECT_TRUE(readSectionLabels(path("empty.csv")).empty());
  const auto read = readSectionLabels(
      writeText("crlf.csv", "stamp_s,cover,monotonous_wall\r\n5,long_cover,1\r\n\r\n"));
  ASSERT_EQ(read.size(), 1u);
  EXPECT_EQ(read[0].cover, CoverKind::kLongCover);
  EXPECT_TRUE(read[0].monotonous_wall);
}

TEST_F(SectionLabelsTest, LabelAtTakesTheLastLabelAtOrBefore) {
  const auto labels = someLabels();
  EXPECT_EQ(labelAt(labels, 0.0).cover, CoverKind::kOpenSky);  // before the start: the first
  EXPECT_EQ(labelAt(labels, 1'700'000'012.5).cover, CoverKind::kShortCover);
  EXPECT_EQ(labelAt(labels, 1'700'000'020.0).cover, CoverKind::kShortCover);
  EXPECT_TRUE(labelAt(labels, 1'700'000'030.25).monotonous_wall);  // equal stamps: the later line wins
}

TEST_F(SectionLabelsTest, MalformedInputNamesFileLineAndField) {
  const std::string head = "stamp_s,cover,monotonous_wall\n";
  const auto error = [&](const std::string& content) {
    const auto file = writeText("bad.csv", content);
    return errorOf([&] { readSectionLabels(file); });
  };
  const std::string name = path("bad.csv").string();
  EXPECT_CONTAINS(error(""), name + ":1: expected header");
  EXPECT_CONTAINS(error("t,cover,wall\n"), ":1: expected header");
  EXPECT_CONTAINS(error("stamp_s,cover,monotonous_wall_x\n"), ":1: expected header");
  EXPECT_CONTAINS(error(head + "1,open_sky\n"), name + ":2: expected 3 fields, got 2");
  EXPECT_CONTAINS(error(head + "one,open_sky,0\n"), ":2: field stamp_s");
  EXPECT_CONTAINS(error(head + "1,tunnel,0\n"), ":2: field cover: unknown kind 'tunnel'");
  EXPECT_CONTAINS(error(head + "1,open_sky,2\n"), ":2: field monotonous_wall");
  EXPECT_CONTAINS(error(head + "1,open_sky,yes\n"), ":2: field monotonous_wall");
  EXPECT_CONTAINS(error(head + "2,open_sky,0\n1,open_sky,0\n"), ":3: field stamp_s: time goes backwards");
}

}  // namespace
}  // namespace rivermap::io
