// Checksums and splitting. The sentences are from receivers (or checked with an independent XOR), never
// produced by our own writer.
#include <gtest/gtest.h>

#include "shared/nmea/nmea_sentence.hpp"

namespace rivermap::nmea {
namespace {

constexpr const char* kTrimbleGga =
    "$GNGGA,132819.60,4134.49795459,N,09345.03431408,W,2,10,0.9,278.161,M,-31.442,M,6.6,0133*6A";

TEST(nmea_sentence, AcceptsReceiverChecksums) {
  EXPECT_TRUE(hasValidChecksum(kTrimbleGga));
  EXPECT_TRUE(hasValidChecksum("$GPGGA,123519,4807.038,N,01131.000,E,1,08,0.9,545.4,M,46.9,M,,*47"));
  EXPECT_TRUE(hasValidChecksum("$GPHDT,274.07,T*03"));
  EXPECT_TRUE(hasValidChecksum("!AIVDM,1,1,,B,13aDp<PP000IwSlN?Wm@0?wN2<1T,0*29"));
}

TEST(nmea_sentence, AcceptsLineEndingsAndLowerCaseHex) {
  EXPECT_TRUE(hasValidChecksum(std::string(kTrimbleGga) + "\r\n"));
  EXPECT_TRUE(hasValidChecksum("$GNGGA,132819.60,4134.49795459,N,09345.03431408,W,2,10,0.9,278.161,M,-31.442,M,"
                               "6.6,0133*6a"));
}

TEST(nmea_sentence, RejectsWrongMissingOrMalformedChecksums) {
  EXPECT_FALSE(hasValidChecksum("$GPGGA,123519,4807.038,N,01131.000,E,1,08,0.9,545.4,M,46.9,M,,*48"));
  EXPECT_FALSE(hasValidChecksum("$GPGGA,123519,4807.039,N,01131.000,E,1,08,0.9,545.4,M,46.9,M,,*47"));
  EXPECT_FALSE(hasValidChecksum("$GPGGA,123519,4807.038,N,01131.000,E,1,08,0.9,545.4,M,46.9,M,,"));
  EXPECT_FALSE(hasValidChecksum("$GPGGA,123519,4807.038,N,01131.000,E,1,08,0.9,545.4,M,46.9,M,,*4"));
  EXPECT_FALSE(hasValidChecksum("$GPGGA,123519,4807.038,N,01131.000,E,1,08,0.9,545.4,M,46.9,M,,*4G"));
  EXPECT_FALSE(hasValidChecksum("GPGGA,123519,4807.038,N,01131.000,E,1,08,0.9,545.4,M,46.9,M,,*47"));
  EXPECT_FALSE(hasValidChecksum(""));
  EXPECT_FALSE(hasValidChecksum("$*00x"));
}

TEST(nmea_sentence, ChecksumStateTellsAbsentFromWrong) {
  EXPECT_EQ(checksumState("$GPGGA,123519,4807.038,N,01131.000,E,1,08,0.9,545.4,M,46.9,M,,*47\r\n"),
            ChecksumState::kValid);
  EXPECT_EQ(checksumState("$GPGGA,123519,4807.038,N,01131.000,E,1,08,0.9,545.4,M,46.9,M,,\r\n"),
            ChecksumState::kAbsent);
  EXPECT_EQ(checksumState("$GPGGA,123519,4807.038,N,01131.000,E,1,08,0.9,545.4,M,46.9,M,,*4"), ChecksumState::kWrong);
  EXPECT_EQ(checksumState("$GPGGA,123519,4807.038,N,01131.000,E,1,08,0.9,545.4,M,46.9,M,,*48"), ChecksumState::kWrong);
  EXPECT_EQ(checksumState("$GPGGA,123519*,4807.038"), ChecksumState::kWrong);  // a '*' that ends nothing
  EXPECT_EQ(checksumState(""), ChecksumState::kAbsent);
}

TEST(nmea_sentence, SentencesOnALineStartAtEachDollar) {
  const LineSentences doubled = sentencesOnLine("$$GPHDT,274.07,T*03");
  ASSERT_EQ(doubled.sentences.size(), 1u);
  EXPECT_EQ(doubled.sentences[0], "$GPHDT,274.07,T*03");
  EXPECT_TRUE(doubled.noise.empty());

  const LineSentences cut = sentencesOnLine("\xff\x01$GPGGA,1235$$GPHDT,274.07,T*03");
  EXPECT_EQ(cut.noise, "\xff\x01");
  ASSERT_EQ(cut.sentences.size(), 2u);
  EXPECT_EQ(cut.sentences[0], "$GPGGA,1235");
  EXPECT_EQ(cut.sentences[1], "$GPHDT,274.07,T*03");

  const LineSentences ais = sentencesOnLine("!AIVDM,1,1,,B,13aDp<PP000IwSlN?Wm@0?wN2<1T,0*29");
  ASSERT_EQ(ais.sentences.size(), 1u);
  EXPECT_EQ(ais.sentences[0].front(), '!');

  const LineSentences none = sentencesOnLine("no sentence here");
  EXPECT_TRUE(none.sentences.empty());
  EXPECT_EQ(none.noise, "no sentence here");
  EXPECT_TRUE(sentencesOnLine("$$").sentences.empty());
}

TEST(nmea_sentence, PrintableAsciiOnly) {
  EXPECT_TRUE(isPrintableAscii("$GPHDT,274.07,T*03"));
  EXPECT_FALSE(isPrintableAscii("$GPHDT,274.07,\x01T"));
  EXPECT_FALSE(isPrintableAscii("$GPHDT,274.07,\tT"));
  EXPECT_FALSE(isPrintableAscii("$GPHDT,\xb5\x62"));
}

TEST(nmea_sentence, WithChecksumAppendsTheXorInUpperCaseHex) {
  EXPECT_EQ(withChecksum("GPGGA,123519,4807.038,N,01131.000,E,1,08,0.9,545.4,M,46.9,M,,"),
            "$GPGGA,123519,4807.038,N,01131.000,E,1,08,0.9,545.4,M,46.9,M,,*47");
  EXPECT_EQ(withChecksum("GPHDT,274.07,T"), "$GPHDT,274.07,T*03");
  EXPECT_EQ(withChecksum(""), "$*00");
}

TEST(nmea_sentence, SplitsAddressAndFields) {
  const auto sentence = splitSentence(kTrimbleGga);
  ASSERT_TRUE(sentence);
  EXPECT_EQ(sentence->address, "GNGGA");
  EXPECT_EQ(sentence->talker, "GN");
  EXPECT_EQ(sentence->type, "GGA");
  EXPECT_FALSE(sentence->proprietary);
  ASSERT_EQ(sentence->fields.size(), 14u);
  EXPECT_EQ(sentence->fields[0], "132819.60");
  EXPECT_EQ(sentence->fields[13], "0133");  // without "*6A"
}

TEST(nmea_sentence, RecognisesProprietaryAndEncapsulatedSentences) {
  const auto mtk = splitSentence("$PMTK001,320,2*30");
  ASSERT_TRUE(mtk);
  EXPECT_TRUE(mtk->proprietary);
  EXPECT_EQ(mtk->address, "PMTK001");
  EXPECT_TRUE(mtk->type.empty());
  const auto ais = splitSentence("!AIVDM,1,1,,B,13aDp<PP000IwSlN?Wm@0?wN2<1T,0*29");
  ASSERT_TRUE(ais);
  EXPECT_TRUE(ais->encapsulated);
  EXPECT_EQ(ais->type, "VDM");
}

TEST(nmea_sentence, RejectsAddressesThatAreNotTalkerAndType) {
  EXPECT_FALSE(splitSentence("$GPGGAX,1*00"));
  EXPECT_FALSE(splitSentence("$GP,1*00"));
  EXPECT_FALSE(splitSentence("$gpgga,1*00"));
  EXPECT_FALSE(splitSentence("$,1*00"));
  EXPECT_FALSE(splitSentence("GPGGA,1*00"));
}

}  // namespace
}  // namespace rivermap::nmea
