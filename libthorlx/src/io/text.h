#pragma once
// Text helpers shared by the channel-file readers and writers (ISO-MME, CSV,
// mapping files): trimming, case, ISO codes, locale-independent numbers that
// round-trip exactly, and unique temporary names for atomic writes.

#include <cstddef>
#include <string>
#include <vector>

namespace thorlx::io::text {

/// One line of a text file, numbered from 1, without its line end.
struct TextLine {
    std::size_t number;
    std::string text;
};
/// The lines of a file's text: a UTF-8 byte-order mark dropped; line ends LF, CR LF or
/// a lone CR (old Macintosh exports), so a lab's file reads whatever wrote it.
std::vector<TextLine> splitLines(std::string all);

std::string trim(const std::string& s);
std::string lower(std::string s);
/// 16 letters or digits.
bool isIsoCode(const std::string& code);
std::string quote(const std::string& s);

enum class NumberStatus { ok, not_a_number, not_finite, out_of_range };
/// Whole-string, locale-independent parse (strtod would follow LC_NUMERIC); a leading '+' is allowed.
NumberStatus parseDouble(const std::string& text, double& out);
/// What is wrong with `text`, for an error message.
std::string numberProblem(NumberStatus st, const std::string& text);
/// The shortest text that reads back to the same double.
std::string formatDouble(double v);
/// A random tag for temporary file and folder names.
std::string randomTag();

}  // namespace thorlx::io::text
