// Names fitted to table columns: cut at character boundaries, widths in terminal columns.
#include <gtest/gtest.h>

#include "shapeprint/util/format.h"

using shapeprint::fit_columns;
using shapeprint::pad_columns;

TEST(FitColumns, PadsAndCutsAsciiToExactlyTheWidth) {
  EXPECT_EQ(fit_columns("bunny", 8), "bunny   ");
  EXPECT_EQ(fit_columns("bunny", 8, true), "   bunny");
  EXPECT_EQ(fit_columns("bun_zipper_res2", 8), "bun_zipp");
}

TEST(FitColumns, NeverCutsACharacterAndCountsWideOnesTwice) {
  // "é" is two bytes and one column: eight of them fill eight columns in 16 bytes.
  EXPECT_EQ(fit_columns("ééééééééé", 8), "éééééééé");
  // CJK characters take two columns: three fit in seven, with one space left over.
  EXPECT_EQ(fit_columns("名前名前", 7), "名前名 ");
  // A combining accent adds no width.
  EXPECT_EQ(fit_columns("e\u0301tude", 5), "e\u0301tude");
  // A truncated sequence at the end is dropped, not half printed.
  EXPECT_EQ(fit_columns(std::string("ab\xC3"), 4), "ab  ");
}

TEST(PadColumns, PadsByDisplayColumnsAndNeverCuts) {
  EXPECT_EQ(pad_columns("cup", 6), "cup   ");
  EXPECT_EQ(pad_columns("\u540d\u524d", 6), "\u540d\u524d  ");  // two wide characters, four columns
  EXPECT_EQ(pad_columns("airplane_longer", 6), "airplane_longer");
}
