#pragma once
// The sizes a MAT file declares, checked against the bytes that hold them before matio
// reads the file. matio allocates what a header declares (a variable name of 4 GB, a cell
// of 2^32 elements, a rank of 2^30) before it looks at the data, so a hostile header of a
// few bytes can make it allocate gigabytes (found by fuzzing, fuzz/dataset_mat_fuzz.cpp).
// The check walks the file as matio does: MAT v4 (a 20-byte header per variable) and
// MAT v5/v7 (tagged elements, miCOMPRESSED ones inflated); v7.3 (HDF5) files are refused,
// their layout cannot be checked without reading them through HDF5 first.
#include <cstddef>
#include <span>
#include <string>

namespace fesctl::ident {

/// The most elements a variable fesctl reads may declare: 10 million samples (almost 3 h
/// at 1 kHz).
inline constexpr std::size_t kMaxMatElements = 10'000'000;
/// The most bytes one miCOMPRESSED element may inflate to (the largest variable fesctl
/// reads, as doubles, plus room for its header and the other small variables).
inline constexpr std::size_t kMaxMatInflatedBytes = 8 * kMaxMatElements + (1u << 20);

/// Throws std::invalid_argument naming the file, the variable (or the byte offset where no
/// name is known yet) and the sizes when a variable declares more than the file holds for
/// it: a tag or header cut short, a size beyond its element or the file, dimensions whose
/// elements need more bytes than the data holds, a compressed element that does not
/// inflate or inflates to more than kMaxMatInflatedBytes; and when a variable named in
/// `checked` declares more than kMaxMatElements elements or is not a dense numeric or
/// char array. A file that is not a MAT file at all is left to matio to refuse.
void check_mat_file(const std::string& path, std::span<const std::string> checked);

}  // namespace fesctl::ident
