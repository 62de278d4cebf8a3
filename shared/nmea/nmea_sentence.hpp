#pragma once
// NMEA 0183 framing. A sentence is a start character ('$', or '!' for encapsulated data such as AIS), an
// address (talker + type like "GNGGA", or 'P' + maker code for proprietary sentences), comma-separated
// fields, then '*' and two hex digits: the XOR of every character between the start character and the '*'.
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace rivermap::nmea {

/// True when `sentence` ("$GNGGA,...*6A"; trailing CR, LF and blanks allowed) ends in '*' and two hex digits
/// (either case) that equal its checksum. A sentence without a checksum is not valid: without it a line cut
/// short by a serial dropout cannot be told from a whole one.
bool hasValidChecksum(std::string_view sentence);

/// "$" + body + "*XX" with the upper-case hex checksum; `body` has neither the '$' nor the '*'.
std::string withChecksum(std::string_view body);

/// A sentence split into address and fields. The views point into the text given to splitSentence().
struct Sentence {
  std::string_view address;  ///< "GNGGA", "PMTK001", "AIVDM"
  std::string_view talker;   ///< "GN", "GP", ...; empty for proprietary sentences
  std::string_view type;     ///< "GGA", "RMC", ...; empty for proprietary sentences
  bool proprietary = false;   ///< "$P..."
  bool encapsulated = false;  ///< "!..." (AIS and other six-bit payloads)
  std::vector<std::string_view> fields;  ///< the fields after the address, without the checksum
};

/// Splits a sentence whose checksum has already been checked. nullopt when there is no start character or the
/// address is neither proprietary nor two talker letters and three type letters.
std::optional<Sentence> splitSentence(std::string_view sentence);

/// `line` without the trailing CR, LF, blanks and tabs that serial captures and editors leave.
std::string_view trimLineEnd(std::string_view line);

}  // namespace rivermap::nmea
