// libFuzzer harness for the checkpoint's plain checks (src/core/checkpoint_verify.h):
// checkCheckpointHeader, checkStatedCount, checkRankCounts, parseChecksumText, headerDigest
// and checksumOfValues, fed doubles and strings decoded from the input (the counts sometimes
// made consistent, so the accepting paths are reached too). The input is a sequence of
// records, each a byte choosing the check and then its fields, read front to back (past the
// end every byte is 0): a flag or small number is one byte, a double is one byte naming an
// edge value (0-18, see edgeOrRaw) or, for any other byte, the 8 bytes (little-endian) after
// it, a string is a length byte and that many bytes, a 64-bit integer 8 bytes: so the seeds
// (tests/fuzz/corpus/checkpoint_checks/) are written by hand, each check valid and at edges.
// A finding is a crash, a sanitizer report, a timeout, an out-of-memory, or a broken
// promise, checked with abort():
//  - a refusal is one non-empty line without control bytes;
//  - an accepted header has the format, version 2 and a whole number of ranks in 1..2^24;
//  - an accepted count is finite, whole, non-negative, at most 2^40 and the number of values
//    after it; accepted rank counts are one per rank and add up to the dataset's values;
//  - parseChecksumText accepts only what checksumText writes, and reads back what it wrote;
//  - headerDigest is 16 hex digits and the same for the same input;
//  - the checksum of values split over any number of ranks is the checksum of the whole.
#include "core/checkpoint_verify.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <limits>
#include <string>
#include <vector>

using namespace tsunagi;

namespace {

void require(bool ok) {
  if (!ok) std::abort();
}

class Reader {
public:
  Reader(const uint8_t *data, size_t size) : data_(data), size_(size) {}
  size_t remaining() const { return size_ - at_; }
  unsigned byte() { return at_ < size_ ? data_[at_++] : 0; }
  bool flag() { return byte() & 1; }
  std::uint64_t word() {
    std::uint64_t w = 0;
    for (int k = 0; k < 8; ++k) w |= (std::uint64_t)byte() << (8 * k);
    return w;
  }
  std::string text() {
    const size_t n = std::min<size_t>(byte(), remaining());
    const std::string s(reinterpret_cast<const char *>(data_ + at_), n);
    at_ += n;
    return s;
  }

private:
  const uint8_t *data_;
  size_t size_, at_ = 0;
};

void checkRefusal(const std::string &message) {
  require(!message.empty());
  for (const char c : message) require((unsigned char)c >= 0x20 && c != 0x7f);
}

double edgeOrRaw(Reader &in) {
  constexpr double inf = std::numeric_limits<double>::infinity();
  static const double edges[] = {
      0.0, -0.0, 1.0, 2.0, -1.0, 0.5, 3.0, kCheckpointVersion,        // 0-7
      kMostRanks, kMostRanks + 1, kMostRankValues, kMostRankValues + 1, // 8-11
      9007199254740992.0, 2147483648.0, 1e300, 4.9e-324,               // 12-15: 2^53, 2^31
      inf, -inf, std::numeric_limits<double>::quiet_NaN()};            // 16-18
  const unsigned pick = in.byte();
  if (pick < sizeof edges / sizeof *edges) return edges[pick];
  const std::uint64_t bits = in.word();
  double x;
  std::memcpy(&x, &bits, sizeof x);
  return x;
}

bool isCount(double x, double most) { return std::isfinite(x) && x >= 0 && x <= most && x == std::floor(x); }

void header(Reader &in) {
  CheckpointHeader h;
  h.has_format = in.flag();
  h.has_version = in.flag();
  h.has_ranks = in.flag();
  h.format = in.flag() ? std::string(kCheckpointFormat) : in.text();
  h.version = edgeOrRaw(in);
  h.ranks = edgeOrRaw(in);
  const std::string problem = checkCheckpointHeader(h);
  if (!problem.empty()) return checkRefusal(problem);
  require(h.has_format && h.format == kCheckpointFormat && h.has_version && h.version == kCheckpointVersion);
  require(h.has_ranks && isCount(h.ranks, kMostRanks) && h.ranks >= 1);
}

std::vector<double> values(Reader &in, size_t most) {
  std::vector<double> v(std::min<size_t>(in.byte(), most));
  for (double &x : v) x = edgeOrRaw(in);
  return v;
}

void statedCount(Reader &in) {
  std::vector<double> data = values(in, 64);
  if (!data.empty() && in.flag()) data[0] = (double)(data.size() - 1);
  const std::string problem = checkStatedCount("fuzz", data);
  if (!problem.empty()) return checkRefusal(problem);
  require(!data.empty() && isCount(data[0], kMostRankValues) && data[0] == (double)(data.size() - 1));
}

void rankCounts(Reader &in) {
  std::vector<double> data = values(in, 64);
  if (!data.empty() && in.flag()) data[0] = (double)(data.size() - 1);
  double ranks = data.empty() ? 0 : (double)(data.size() - 1);
  if (in.flag()) ranks = edgeOrRaw(in);
  double sum = 0;
  for (size_t r = 1; r < data.size(); ++r) sum += data[r];
  const double dataset_values = in.flag() ? sum : edgeOrRaw(in);
  const std::string problem = checkRankCounts("fuzz", data, ranks, dataset_values);
  if (!problem.empty()) return checkRefusal(problem);
  require(!data.empty() && data[0] == (double)(data.size() - 1) && ranks == data[0]);
  unsigned __int128 exact = 0;
  for (size_t r = 1; r < data.size(); ++r) {
    require(isCount(data[r], kMostRankValues));
    exact += (std::uint64_t)data[r];
  }
  // Below 2^53 every whole number is a double: the sum is exact there.
  if (dataset_values < 9007199254740992.0) require(exact == (unsigned __int128)dataset_values);
}

void checksumText(Reader &in) {
  const std::string text = in.text();
  std::string kind;
  std::uint64_t sum = 0;
  if (parseChecksumText(text, &kind, &sum)) require(tsunagi::checksumText(kind, sum) == text);
  static const char *const kinds[] = {"values", "rank_values", "field"};
  const std::string written = tsunagi::checksumText(kinds[in.byte() % 3], in.word());
  require(parseChecksumText(written, &kind, &sum) && tsunagi::checksumText(kind, sum) == written);
}

void digest(Reader &in) {
  const double version = edgeOrRaw(in), ranks = edgeOrRaw(in);
  const std::string code = in.text(), case_text = in.text();
  const std::string d = headerDigest(version, ranks, code, case_text);
  require(d.size() == 16 && d.find_first_not_of("0123456789abcdef") == std::string::npos);
  require(headerDigest(version, ranks, code, case_text) == d);
}

void checksumSplit(Reader &in) {
  const std::uint64_t first = in.flag() ? 0 : in.word();
  const std::vector<double> v = values(in, 256);
  const std::uint64_t whole = checksumOfValues(first, v.data(), v.size());
  std::uint64_t parts = 0;
  for (size_t from = 0; from < v.size();) {
    // The next rank's share (it may hold none); the last takes the rest.
    const size_t n = in.remaining() == 0 ? v.size() - from : std::min<size_t>(in.byte(), v.size() - from);
    parts += checksumOfValues(first + from, v.data() + from, n);
    from += n;
  }
  require(parts == whole);
}

} // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size) {
  Reader in(data, size);
  try {
    while (in.remaining() > 0) {
      switch (in.byte() % 6) {
      case 0: header(in); break;
      case 1: statedCount(in); break;
      case 2: rankCounts(in); break;
      case 3: checksumText(in); break;
      case 4: digest(in); break;
      default: checksumSplit(in); break;
      }
    }
  } catch (...) {
    std::abort(); // the checks promise never to throw
  }
  return 0;
}
