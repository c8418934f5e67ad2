#pragma once
// The sizing field of a packing: a target size per control vertex, painted by the designer or
// read from a file, interpolated over the limit surface by the subdivision basis (seed paper
// 000_*, section 4.3 and eq. 11).
#include <span>
#include <string>
#include <vector>

namespace cw::core {

/** Throws InputError naming the first value that is not a positive finite number, or the
 *  count when it is not `vertexCount` (one value per control vertex). `what` names the source
 *  in the message ("sizing file f.txt"). */
void validateSizing(std::span<const double> values, int vertexCount, const std::string& what = "sizing field");

/** Sizing values from text: either JSON (an array of numbers, or an object whose "sizing" is
 *  one) or plain numbers separated by white space or commas, with '#' starting a comment that
 *  runs to the end of the line. Validated as above. Throws InputError naming the line of a
 *  word that is not a number. */
std::vector<double> parseSizing(const std::string& text, int vertexCount, const std::string& what = "sizing field");

/** parseSizing of a file's contents; InputError when it cannot be read. */
std::vector<double> loadSizingFile(const std::string& path, int vertexCount);

}  // namespace cw::core
