#pragma once
// NMEA 0183 framing. A sentence is a start character ('$', or '!' for encapsulated data such as AIS), an
// address (talker + type like "GNGGA", or 'P' + maker code for proprietary sentences), comma-separated
// fields, then '*' and two hex digits: the XOR of every character between the start character and the '*'.
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace rivermap::nmea {

enum class ChecksumState { kValid, kWrong, kAbsent };

/// For `sentence` ("$GNGGA,...*6A"; trailing CR, LF and blanks allowed): kAbsent when it has no '*' (NMEA makes
/// the checksum optional, and gpsd accepts sentences without one); kValid when it ends in '*' and two hex digits
/// (either case) that equal its checksum; kWrong for anything else after a '*'.
ChecksumState checksumState(std::string_view sentence);
/// checksumState() == kValid. Only a checksum tells a line cut short by a serial dropout from a whole one.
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

/// The sentences on one line of a receiver's output. Each '$' begins one, also inside another (gpsd's reader
/// restarts at a '$' too, so a sentence cut short does not spoil the next); a '!' begins one where no '$' came
/// before it. A '$' directly followed by another begins nothing (receivers that write "$$GPGGA").
struct LineSentences {
  std::string_view noise;                   ///< the text before the first sentence; all of a line without any
  std::vector<std::string_view> sentences;  ///< each from its '$' or '!' up to the next '$' or the line's end
};
LineSentences sentencesOnLine(std::string_view line);

/// True when every character is printable ASCII (0x20..0x7E), as NMEA 0183 requires of a sentence.
bool isPrintableAscii(std::string_view text);

/// `line` without the trailing CR, LF, blanks and tabs that serial captures and editors leave.
std::string_view trimLineEnd(std::string_view line);

}  // namespace rivermap::nmea
