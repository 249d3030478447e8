#include "fesctl/ident/mat_file_check.hpp"

#include <zlib.h>

#include <algorithm>
#include <cstdint>
#include <fstream>
#include <iterator>
#include <limits>
#include <stdexcept>
#include <vector>

#include <fmt/format.h>

namespace fesctl::ident {

namespace {

using Bytes = std::span<const std::uint8_t>;

// MAT-5 data types and array classes (MATLAB "MAT-File Format", Tables 1-1 and 1-3).
constexpr std::uint32_t kMiInt8 = 1, kMiInt32 = 5, kMiUint32 = 6, kMiMatrix = 14, kMiCompressed = 15;
constexpr std::uint32_t kMxCell = 1, kMxStruct = 2, kMxObject = 3, kMxChar = 4, kMxSparse = 5, kMxUint64 = 15,
                        kMxFunction = 16, kMxOpaque = 17;
constexpr int kMaxRank = 32;
constexpr int kMaxDepth = 16;  // cells and structs inside cells and structs
constexpr std::uint64_t kSaturated = std::numeric_limits<std::uint64_t>::max();

std::uint64_t mul_saturated(std::uint64_t a, std::uint64_t b) {
  if (a != 0 && b > kSaturated / a) return kSaturated;
  return a * b;
}

// Bytes per stored element of a MAT-5 data type; 0 for a type that holds no numbers.
std::uint64_t packed_size(std::uint32_t type) {
  switch (type) {
    case 1:
    case 2:
    case 16:
      return 1;  // miINT8, miUINT8, miUTF8 (at least one byte a char)
    case 3:
    case 4:
    case 17:
      return 2;  // miINT16, miUINT16, miUTF16
    case 5:
    case 6:
    case 7:
    case 18:
      return 4;  // miINT32, miUINT32, miSINGLE, miUTF32
    case 9:
    case 12:
    case 13:
      return 8;  // miDOUBLE, miINT64, miUINT64
    default:
      return 0;
  }
}

std::string dims_text(const std::vector<std::uint64_t>& dims) {
  std::string s;
  for (std::size_t i = 0; i < dims.size(); ++i) s += fmt::format("{}{}", i == 0 ? "" : " x ", dims[i]);
  return s;
}

class MatChecker {
 public:
  MatChecker(const std::string& path, std::span<const std::string> checked)
      : path_(path), checked_(checked) {}

  void file(Bytes b) {
    // As matio's Mat_Open decides: a 128-byte header with the endian indicator and version
    // 0x0100 (v5/v7) or 0x0200 (v7.3), anything else is tried as MAT v4.
    if (b.size() >= 128 && ((b[126] == 'I' && b[127] == 'M') || (b[126] == 'M' && b[127] == 'I'))) {
      swap_ = b[126] == 'M';
      const unsigned hi = swap_ ? b[124] : b[125], lo = swap_ ? b[125] : b[124];
      const unsigned version = (hi << 8u) | lo;
      if (version == 0x0100) return v5(b);
      if (version == 0x0200) {
        throw std::invalid_argument(fmt::format(
            "{}: a MAT v7.3 (HDF5) file; fesctl reads MAT v4 and v5/v7 files (save with -v7)", path_));
      }
    }
    v4(b);
  }

 private:
  struct Tag {
    std::uint32_t type = 0;
    std::uint32_t nbytes = 0;
    std::size_t data = 0;  ///< where the data starts
    std::size_t end = 0;   ///< where the data ends
    std::size_t next = 0;  ///< where the next element starts (8-byte aligned)
  };

  std::uint32_t u32(Bytes b, std::size_t at) const {
    std::uint32_t v = 0;
    for (int i = 0; i < 4; ++i) {
      const std::uint32_t byte = b[at + static_cast<std::size_t>(swap_ ? 3 - i : i)];
      v |= byte << (8 * i);
    }
    return v;
  }

  [[noreturn]] void fail(const std::string& where, const std::string& what) const {
    throw std::invalid_argument(fmt::format("{}: {} {}", path_, where, what));
  }

  // Fails unless `n` bytes of `what` start at `at` of `b`.
  void need(Bytes b, std::size_t at, std::size_t n, const std::string& where, const std::string& what) const {
    const std::size_t left = at > b.size() ? 0 : b.size() - at;
    if (left < n) fail(where, fmt::format("has its {} cut short: {} bytes left of {}", what, left, n));
  }

  // The tag at `at` of `b` and its data, both inside `b` (small data element format: type
  // and size in one word, up to 4 bytes of data in the next).
  Tag tag(Bytes b, std::size_t at, const std::string& where, const char* what) const {
    need(b, at, 8, where, std::string(what) + " tag");
    Tag t;
    const std::uint32_t first = u32(b, at);
    if ((first >> 16) != 0) {
      t.type = first & 0xffffu;
      t.nbytes = first >> 16;
      if (t.nbytes > 4)
        fail(where, fmt::format("has a small {} element declaring {} bytes (at most 4)", what, t.nbytes));
      t.data = at + 4;
      t.end = t.data + t.nbytes;
      t.next = at + 8;
      return t;
    }
    t.type = first;
    t.nbytes = u32(b, at + 4);
    t.data = at + 8;
    if (t.nbytes > b.size() - t.data) {
      fail(where, fmt::format("declares {} bytes of {} but only {} follow its tag", t.nbytes, what,
                              b.size() - t.data));
    }
    t.end = t.data + t.nbytes;
    t.next = std::min<std::size_t>(t.data + ((t.nbytes + 7u) & ~std::size_t{7}), b.size());
    return t;
  }

  bool is_checked(const std::string& name) const {
    return std::find(checked_.begin(), checked_.end(), name) != checked_.end();
  }

  void v5(Bytes b) {
    std::size_t at = 128;
    while (at < b.size()) {
      const std::string where = fmt::format("the element at byte {}", at);
      need(b, at, 8, where, "tag");
      const std::uint32_t type = u32(b, at);
      const std::uint32_t nbytes = u32(b, at + 4);
      if (nbytes > b.size() - at - 8) {
        fail(where,
             fmt::format("declares {} bytes but the file holds {} after its tag", nbytes, b.size() - at - 8));
      }
      const Bytes data = b.subspan(at + 8, nbytes);
      if (type == kMiMatrix) {
        if (nbytes != 0) matrix(data, where, 0, true);  // an empty element: matio skips it
      } else if (type == kMiCompressed) {
        const std::string compressed = fmt::format("the compressed element at byte {}", at);
        const std::vector<std::uint8_t> inflated = inflate(data, compressed);
        const Tag t = tag(inflated, 0, compressed, "inflated matrix");
        if (t.type != kMiMatrix)
          fail(compressed, fmt::format("inflates to an element of type {}, not a matrix", t.type));
        matrix(Bytes(inflated).subspan(t.data, t.nbytes), compressed, 0, true);
      } else {
        fail(where, fmt::format("has the type {}, not a matrix (14) or compressed (15)", type));
      }
      at += 8 + static_cast<std::size_t>(nbytes);  // as matio steps: no padding between top-level elements
    }
  }

  std::vector<std::uint8_t> inflate(Bytes in, const std::string& where) const {
    z_stream z{};
    if (inflateInit(&z) != Z_OK) throw std::runtime_error("mat: zlib inflateInit failed");
    // zlib's API is not const-correct; it only reads next_in.
    z.next_in = const_cast<Bytef*>(in.data());
    z.avail_in = static_cast<uInt>(in.size());
    std::vector<std::uint8_t> out;
    constexpr std::size_t kChunk = 64 * 1024;
    for (;;) {
      const std::size_t old = out.size();
      if (old >= kMaxMatInflatedBytes) {
        inflateEnd(&z);
        fail(where, fmt::format("inflates to more than {} bytes", kMaxMatInflatedBytes));
      }
      out.resize(old + kChunk);
      z.next_out = out.data() + old;
      z.avail_out = static_cast<uInt>(kChunk);
      const int rc = ::inflate(&z, Z_NO_FLUSH);
      out.resize(old + kChunk - z.avail_out);
      if (rc == Z_STREAM_END) break;
      if (rc != Z_OK) {
        const std::string why =
            rc == Z_BUF_ERROR ? std::string("is cut short")
                              : fmt::format("does not inflate ({})", z.msg != nullptr ? z.msg : "zlib error");
        inflateEnd(&z);
        fail(where, fmt::format("of {} compressed bytes {}", in.size(), why));
      }
    }
    inflateEnd(&z);
    return out;
  }

  // The contents of one miMATRIX element (after its tag), as matio's Mat_VarReadNextInfo
  // walks them: array flags, dimensions, name, then per class.
  void matrix(Bytes b, const std::string& where, int depth, bool top) {
    if (depth > kMaxDepth) fail(where, fmt::format("nests cells or structs more than {} deep", kMaxDepth));
    const Tag flags = tag(b, 0, where, "array flags");
    if (flags.type != kMiUint32 || flags.nbytes < 8) {
      fail(where, fmt::format("has array flags of type {} and {} bytes, not 8 bytes of miUINT32", flags.type,
                              flags.nbytes));
    }
    const std::uint32_t cls = u32(b, flags.data) & 0xffu;
    const bool complex = (u32(b, flags.data) & 0x800u) != 0;
    if (cls == kMxOpaque) return;  // matio reads neither dimensions nor a name of it

    const Tag dims_tag = tag(b, flags.next, where, "dimensions");
    const std::uint32_t rank = dims_tag.nbytes / 4;
    if (dims_tag.type != kMiInt32 || dims_tag.nbytes % 4 != 0 || rank < 1 || rank > kMaxRank) {
      fail(where, fmt::format("has dimensions of type {} and {} bytes, not 1 to {} miINT32", dims_tag.type,
                              dims_tag.nbytes, kMaxRank));
    }
    std::vector<std::uint64_t> dims(rank);
    std::uint64_t count = 1;
    for (std::uint32_t i = 0; i < rank; ++i) {
      dims[i] = u32(b, dims_tag.data + 4 * std::size_t{i});
      if (dims[i] > std::numeric_limits<std::int32_t>::max())
        fail(where, fmt::format("has the negative dimension {}", static_cast<std::int32_t>(dims[i])));
      count = mul_saturated(count, dims[i]);
    }

    const Tag name_tag = tag(b, dims_tag.next, where, "name");
    if (name_tag.type != kMiInt8)
      fail(where, fmt::format("has a name of type {}, not miINT8", name_tag.type));
    std::string name(b.begin() + static_cast<std::ptrdiff_t>(name_tag.data),
                     b.begin() + static_cast<std::ptrdiff_t>(name_tag.end));
    name = name.substr(0, name.find('\0'));  // matio compares the name as a C string
    const std::string label = name.empty() ? where : fmt::format("variable '{}'", name);
    const std::string shape =
        fmt::format("{} = {} elements", dims_text(dims),
                    count == kSaturated ? std::string("too many") : std::to_string(count));

    if (top && is_checked(name)) {
      if (cls == kMxSparse) fail(label, "is sparse, not a dense numeric array");
      if (count > kMaxMatElements)
        fail(label, fmt::format("declares {}, more than {}", shape, kMaxMatElements));
    }
    std::size_t at = name_tag.next;
    if (cls == kMxChar || (cls >= 6 && cls <= kMxUint64)) {
      for (int part = 0; part < (complex ? 2 : 1); ++part) {
        if (count == 0 && at >= b.size()) break;
        const char* what = part == 0 ? "data" : "imaginary data";
        const Tag data = tag(b, at, label, what);
        const std::uint64_t size = packed_size(data.type);
        if (size == 0)
          fail(label, fmt::format("stores its {} as type {}, not a numeric type", what, data.type));
        const std::uint64_t need = mul_saturated(count, size);
        if (need > data.nbytes) {
          fail(label, fmt::format("declares {} ({} bytes as type {}) but its {} holds {} bytes", shape,
                                  need == kSaturated ? std::string("too many") : std::to_string(need),
                                  data.type, what, data.nbytes));
        }
        at = data.next;
      }
    } else if (cls == kMxFunction) {
      // matio reads a function handle's parts from the file position, not from the
      // (possibly inflated) element: their sizes cannot be checked here
      fail(label, "is a function handle, which fesctl does not read");
    } else if (cls == kMxCell) {
      nested(b, at, count, label, shape, depth);
    } else if (cls == kMxStruct || cls == kMxObject) {
      if (cls == kMxObject) at = tag(b, at, label, "class name").next;
      const Tag length = tag(b, at, label, "field name length");
      if (length.type != kMiInt32 || length.nbytes != 4) fail(label, "has no miINT32 field name length");
      const std::uint32_t field_name_bytes = u32(b, length.data);
      const Tag names = tag(b, length.next, label, "field names");
      const std::uint64_t fields = field_name_bytes == 0 ? 0 : names.nbytes / field_name_bytes;
      nested(b, names.next, mul_saturated(count, fields), label, fmt::format("{} x {} fields", shape, fields),
             depth);
    }
    // sparse (not checked by name), other classes: matio reads no more of them here
  }

  // `n` miMATRIX elements from `at`: each needs at least its 8-byte tag.
  void nested(Bytes b, std::size_t at, std::uint64_t n, const std::string& label, const std::string& shape,
              int depth) {
    const std::size_t left = at > b.size() ? 0 : b.size() - at;
    if (mul_saturated(n, 8) > left)
      fail(label, fmt::format("declares {} but holds {} bytes for them", shape, left));
    for (std::uint64_t i = 0; i < n; ++i) {
      const Tag t = tag(b, at, label, "element");
      if (t.type != kMiMatrix) fail(label, fmt::format("holds an element of type {}, not a matrix", t.type));
      if (t.nbytes != 0) {  // an empty element (an empty cell): nothing to read
        matrix(b.subspan(t.data, t.nbytes), fmt::format("{} (element {})", label, i + 1), depth + 1, false);
      }
      at = t.end;
    }
  }

  // MAT v4: per variable a 20-byte header (type MOPT, rows, columns, imaginary flag, name
  // length), the name, the real and imaginary data.
  void v4(Bytes b) {
    std::size_t at = 0;
    while (at < b.size()) {
      const std::string where = fmt::format("the v4 variable at byte {}", at);
      need(b, at, 20, where, "header");
      swap_ = false;
      std::uint32_t type = u32(b, at);
      if (type > 4052) {
        swap_ = true;
        type = u32(b, at);
      }
      if (type > 4052) return;   // not a v4 file at all: matio refuses it
      swap_ = type / 1000 == 1;  // M: 0 little-, 1 big-endian
      const std::uint32_t precision = (type / 10) % 10;
      static constexpr std::uint64_t kSize[] = {8, 4, 4, 2, 2, 1};
      if (precision > 5) return;
      const std::uint64_t rows = u32(b, at + 4), cols = u32(b, at + 8), imaginary = u32(b, at + 12);
      const std::uint32_t name_bytes = u32(b, at + 16);
      if (name_bytes > b.size() - at - 20) {
        fail(where, fmt::format("declares a name of {} bytes but the file holds {} after its header",
                                name_bytes, b.size() - at - 20));
      }
      std::string name(b.begin() + static_cast<std::ptrdiff_t>(at + 20),
                       b.begin() + static_cast<std::ptrdiff_t>(at + 20 + name_bytes));
      name = name.substr(0, name.find('\0'));
      const std::string label = name.empty() ? where : fmt::format("variable '{}'", name);
      const std::uint64_t count = mul_saturated(rows, cols);
      const std::string shape =
          fmt::format("{} x {} = {} elements", rows, cols,
                      count == kSaturated ? std::string("too many") : std::to_string(count));
      if (is_checked(name) && type % 10 == 2) fail(label, "is sparse, not a dense numeric array");
      if (is_checked(name) && count > kMaxMatElements)
        fail(label, fmt::format("declares {}, more than {}", shape, kMaxMatElements));
      const std::uint64_t need =
          mul_saturated(mul_saturated(count, kSize[precision]), imaginary != 0 ? 2 : 1);
      const std::size_t left = b.size() - at - 20 - name_bytes;
      if (need > left) {
        fail(label, fmt::format("declares {} ({} bytes) but the file holds {} after its name", shape,
                                need == kSaturated ? std::string("too many") : std::to_string(need), left));
      }
      at += 20 + name_bytes + static_cast<std::size_t>(need);
    }
  }

  const std::string& path_;
  std::span<const std::string> checked_;
  bool swap_ = false;
};

}  // namespace

void check_mat_file(const std::string& path, std::span<const std::string> checked) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return;  // matio says the file cannot be opened
  const std::vector<std::uint8_t> bytes((std::istreambuf_iterator<char>(in)),
                                        std::istreambuf_iterator<char>());
  MatChecker(path, checked).file(bytes);
}

}  // namespace fesctl::ident
