// CsvReader on arbitrary bytes: every accessor on every row, both separators.
#include <cmath>
#include <cstdio>
#include <cstdlib>

#include "fuzz_support.h"
#include "ssf/datasets/csv_reader.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size == 0) return 0;
  // First byte 'w': whitespace separated; anything else: comma separated.
  const auto separator = data[0] == 'w' ? ssf::CsvReader::Separator::kWhitespace : ssf::CsvReader::Separator::kComma;
  const auto path = ssf::fuzz::scratchDir() / "input.csv";
  ssf::fuzz::writeBytes(path, ssf::fuzz::asText(data + 1, size - 1));
  ssf::fuzz::expectOnlyInputError([&] {
    ssf::CsvReader reader(path.string(), separator);
    std::int64_t previous_line = 0;
    while (reader.next()) {
      SSF_FUZZ_CHECK(reader.lineNumber() > previous_line);
      previous_line = reader.lineNumber();
      SSF_FUZZ_CHECK(reader.fieldCount() >= 1);
      for (std::size_t i = 0; i <= reader.fieldCount(); ++i) {  // one past the end must throw InputError
        ssf::fuzz::expectOnlyInputError([&] { (void)reader.text(i); });
        ssf::fuzz::expectOnlyInputError([&] { (void)reader.int64(i, "int"); });
        ssf::fuzz::expectOnlyInputError([&] {
          const double value = reader.number(i, "number");
          SSF_FUZZ_CHECK(std::isfinite(value));
        });
      }
      ssf::fuzz::expectOnlyInputError([&] { reader.expectFields({"a", "b", "c"}); });
      ssf::fuzz::expectOnlyInputError([&] { reader.expectAtLeast(8, "eight"); });
    }
  });
  return 0;
}
