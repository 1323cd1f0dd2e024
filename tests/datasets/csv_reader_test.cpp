// CsvReader: field splitting, strict numbers, and errors naming file, line, field.
#include <fstream>
#include <string>

#include <gtest/gtest.h>

#include "ssf/datasets/csv_reader.h"
#include "ssf/core/input_error.h"
#include "test_data.h"

namespace ssf {
namespace {

std::string writeFile(const std::string& name, const std::string& text) {
  const auto path = test::makeTempDir("csv") / name;
  std::ofstream(path) << text;
  return path.string();
}

// Runs `read` on the first data line of `text` and returns the InputError it throws.
template <typename Read>
InputError errorOf(const std::string& text, Read read) {
  CsvReader reader(writeFile("bad.csv", text));
  EXPECT_TRUE(reader.next());
  try {
    read(reader);
  } catch (const InputError& e) {
    return e;
  }
  ADD_FAILURE() << "no error for: " << text;
  return InputError("", 0, "", "");
}

TEST(CsvReader, SplitsCommaAndWhitespaceRowsSkippingCommentsAndBlanks) {
  CsvReader comma(writeFile("a.csv", "#header,x\n\n 1 , -2.5e3 ,abc\n   \n7,8,9\n"));
  ASSERT_TRUE(comma.next());
  EXPECT_EQ(comma.lineNumber(), 3);
  ASSERT_EQ(comma.fieldCount(), 3u);
  EXPECT_EQ(comma.int64(0, "a"), 1);
  EXPECT_DOUBLE_EQ(comma.number(1, "b"), -2500.0);
  EXPECT_EQ(comma.text(2), "abc");
  ASSERT_TRUE(comma.next());
  EXPECT_EQ(comma.lineNumber(), 5);
  EXPECT_FALSE(comma.next());

  CsvReader spaces(writeFile("b.txt", "1403636579.763555527   1\t2 +3.5\n"), CsvReader::Separator::kWhitespace);
  ASSERT_TRUE(spaces.next());
  ASSERT_EQ(spaces.fieldCount(), 4u);
  EXPECT_EQ(spaces.text(0), "1403636579.763555527");
  EXPECT_DOUBLE_EQ(spaces.number(3, "d"), 3.5);
}

TEST(CsvReader, NumbersAreStrict) {
  for (const char* bad : {"nan", "inf", "-inf", "1e400", "1.5x", "", "+-5", "0x10", "1;5"}) {
    const InputError e = errorOf(std::string("1,") + bad + "\n", [](CsvReader& r) { r.number(1, "value"); });
    EXPECT_EQ(e.line(), 1) << bad;
    EXPECT_EQ(e.field(), "value") << bad;
  }
  for (const char* bad : {"1.0", "12a", "", "9223372036854775808", "--1"}) {
    const InputError e = errorOf(std::string(bad) + ",2\n", [](CsvReader& r) { r.int64(0, "timestamp"); });
    EXPECT_EQ(e.field(), "timestamp") << bad;
    EXPECT_NE(std::string(e.what()).find("is not an integer"), std::string::npos) << e.what();
  }
  CsvReader ok(writeFile("ok.csv", "-9223372036854775808,+1.25,-0.0\n"));
  ASSERT_TRUE(ok.next());
  EXPECT_EQ(ok.int64(0, "t"), INT64_MIN);
  EXPECT_DOUBLE_EQ(ok.number(1, "x"), 1.25);
  EXPECT_DOUBLE_EQ(ok.number(2, "y"), 0.0);
}

TEST(CsvReader, FieldCountErrorsNameTheFirstMissingField) {
  const InputError truncated = errorOf("\n1,2\n", [](CsvReader& r) { r.expectFields({"t", "x", "y"}); });
  EXPECT_EQ(truncated.line(), 2);
  EXPECT_EQ(truncated.field(), "y");
  EXPECT_NE(std::string(truncated.what()).find("truncated row"), std::string::npos);
  EXPECT_NE(std::string(truncated.what()).find("bad.csv:2: field 'y'"), std::string::npos) << truncated.what();

  const InputError extra = errorOf("1,2,3,4\n", [](CsvReader& r) { r.expectFields({"t", "x", "y"}); });
  EXPECT_NE(std::string(extra.what()).find("extra fields"), std::string::npos);

  const InputError past_end = errorOf("1,2\n", [](CsvReader& r) { r.text(5); });
  EXPECT_EQ(past_end.field(), "column 6");
}

TEST(CsvReader, MissingFileIsAnInputErrorNamingIt) {
  try {
    CsvReader reader("/nonexistent/folder/data.csv");
    FAIL() << "opened a missing file";
  } catch (const InputError& e) {
    EXPECT_EQ(e.file(), "/nonexistent/folder/data.csv");
    EXPECT_EQ(e.line(), 0);
  }
}

}  // namespace
}  // namespace ssf
