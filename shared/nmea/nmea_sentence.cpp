#include "shared/nmea/nmea_sentence.hpp"

#include <cctype>

#include "shared/io/text_fields.hpp"

namespace rivermap::nmea {

namespace {

unsigned char xorOf(std::string_view text) {
  unsigned char sum = 0;
  for (const char c : text) sum = static_cast<unsigned char>(sum ^ static_cast<unsigned char>(c));
  return sum;
}

int hexValue(char c) {
  if (c >= '0' && c <= '9') return c - '0';
  if (c >= 'A' && c <= 'F') return c - 'A' + 10;
  if (c >= 'a' && c <= 'f') return c - 'a' + 10;
  return -1;
}

bool isUpperAlnum(std::string_view text) {
  for (const char c : text)
    if (!std::isupper(static_cast<unsigned char>(c)) && !std::isdigit(static_cast<unsigned char>(c))) return false;
  return true;
}

}  // namespace

std::string_view trimLineEnd(std::string_view line) {
  while (!line.empty() && (line.back() == '\r' || line.back() == '\n' || line.back() == ' ' || line.back() == '\t'))
    line.remove_suffix(1);
  return line;
}

ChecksumState checksumState(std::string_view sentence) {
  sentence = trimLineEnd(sentence);
  if (sentence.find('*') == std::string_view::npos) return ChecksumState::kAbsent;
  if (sentence.size() < 4 || (sentence.front() != '$' && sentence.front() != '!')) return ChecksumState::kWrong;
  const size_t star = sentence.size() - 3;
  if (sentence[star] != '*') return ChecksumState::kWrong;
  const int high = hexValue(sentence[star + 1]);
  const int low = hexValue(sentence[star + 2]);
  if (high < 0 || low < 0) return ChecksumState::kWrong;
  return xorOf(sentence.substr(1, star - 1)) == high * 16 + low ? ChecksumState::kValid : ChecksumState::kWrong;
}

bool hasValidChecksum(std::string_view sentence) { return checksumState(sentence) == ChecksumState::kValid; }

LineSentences sentencesOnLine(std::string_view line) {
  LineSentences on_line;
  size_t start = line.find('$');
  if (const size_t bang = line.substr(0, start).find('!'); bang != std::string_view::npos) start = bang;
  on_line.noise = line.substr(0, start);
  while (start != std::string_view::npos) {
    const size_t next = line.find('$', start + 1);
    const std::string_view sentence = line.substr(start, next == std::string_view::npos ? next : next - start);
    if (sentence != "$") on_line.sentences.push_back(sentence);
    start = next;
  }
  return on_line;
}

bool isPrintableAscii(std::string_view text) {
  for (const char c : text)
    if (c < 0x20 || c > 0x7E) return false;
  return true;
}

std::string withChecksum(std::string_view body) {
  static constexpr char kHex[] = "0123456789ABCDEF";
  const unsigned char sum = xorOf(body);
  std::string sentence;
  sentence.reserve(body.size() + 4);
  sentence += '$';
  sentence += body;
  sentence += '*';
  sentence += kHex[sum >> 4];
  sentence += kHex[sum & 0x0F];
  return sentence;
}

std::optional<Sentence> splitSentence(std::string_view sentence) {
  sentence = trimLineEnd(sentence);
  if (sentence.empty() || (sentence.front() != '$' && sentence.front() != '!')) return std::nullopt;
  Sentence split;
  split.encapsulated = sentence.front() == '!';
  std::string_view body = sentence.substr(1);
  if (const size_t star = body.rfind('*'); star != std::string_view::npos) body = body.substr(0, star);
  auto fields = io::splitFields(body, ',');
  split.address = fields.front();
  fields.erase(fields.begin());
  split.fields = std::move(fields);
  if (split.address.empty() || !isUpperAlnum(split.address)) return std::nullopt;
  if (!split.encapsulated && split.address.front() == 'P') {
    split.proprietary = true;
    return split;
  }
  if (split.address.size() != 5) return std::nullopt;
  split.talker = split.address.substr(0, 2);
  split.type = split.address.substr(2);
  return split;
}

}  // namespace rivermap::nmea
