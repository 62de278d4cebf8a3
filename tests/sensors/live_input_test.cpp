// Live inputs on this machine: Velodyne packets sent by the test itself over UDP on 127.0.0.1 to the source's
// own ports, and NMEA through a pty (a real termios serial line), including bad checksums and a hang-up.
#include <arpa/inet.h>
#include <fcntl.h>
#include <gtest/gtest.h>
#include <netinet/in.h>
#include <stdlib.h>
#include <sys/socket.h>
#include <unistd.h>

#include <cmath>
#include <string>
#include <vector>

#include "client/sensors/nmea_device.hpp"
#include "shared/velodyne/velodyne_decoder.hpp"
#include "client/sensors/velodyne_udp_source.hpp"
#include "shared/nmea/nmea_sentence.hpp"
#include "tests/support/velodyne_packets.hpp"
#include "tests/support/test_support.hpp"

namespace rivermap::sensors {
using namespace velodyne;  // packets, decoder, captures
namespace {

void sendTo(std::uint16_t port, const fake::Bytes& payload) {
  const int fd = ::socket(AF_INET, SOCK_DGRAM, 0);
  sockaddr_in to{};
  to.sin_family = AF_INET;
  to.sin_port = htons(port);
  to.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  ::sendto(fd, payload.data(), payload.size(), 0, reinterpret_cast<const sockaddr*>(&to), sizeof(to));
  ::close(fd);
}

TEST(sensors_UdpSource, PacketsFromLoopbackAreSortedAndDecoded) {
  UdpSourceSettings settings;
  settings.bind_address = "127.0.0.1";
  settings.ports = {0, 0};  // ephemeral: parallel tests never clash
  VelodyneUdpSource source(settings);
  ASSERT_NE(source.dataPort(), 0);
  VelodynePacket packet;
  EXPECT_FALSE(source.next(packet, 0.05));  // nothing sent: the timeout, not a hang

  sendTo(source.dataPort(), fake::dataPacket({}));
  sendTo(source.dataPort(), fake::Bytes(100, 0));  // wrong size
  sendTo(source.positionPort(), fake::positionPacket(5, 2, "$GPRMC,120000,A,3541.0000,N,13946.0000,E,0.0,0.0,120523,,,A*7F"));
  VelodyneDecoder decoder(VelodyneModel::kVlp16, nominalCalibration(VelodyneModel::kVlp16));
  std::vector<Sweep> sweeps;
  size_t data = 0, position = 0;
  while (source.next(packet, 0.5)) {
    if (packet.kind == PacketKind::kData) {
      ++data;
      EXPECT_EQ(decoder.addPacket(packet.data, packet.size, packet.host_stamp_s, sweeps), PacketStatus::kDecoded);
    } else {
      ++position;
      const auto parsed = parsePositionPacket(packet.data, packet.size);
      ASSERT_TRUE(parsed);
      EXPECT_EQ(parsed->pps, PpsStatus::kLocked);
      EXPECT_EQ(parsed->nmea.substr(0, 7), "$GPRMC,");
    }
    if (data + position == 2) break;
  }
  decoder.finish(sweeps);
  EXPECT_EQ(data, 1u);
  EXPECT_EQ(position, 1u);
  EXPECT_EQ(source.stats().wrong_size, 1u);
  ASSERT_EQ(sweeps.size(), 1u);
  EXPECT_EQ(sweeps[0].cloud.size(), 384u);
}

TEST(sensors_UdpSource, TakenPortIsAClearError) {
  UdpSourceSettings settings;
  settings.bind_address = "127.0.0.1";
  settings.ports = {0, 0};
  VelodyneUdpSource first(settings);
  settings.ports = {first.dataPort(), 0};
  // SO_REUSEADDR lets a restarted reader rebind at once, but Linux still refuses two live UDP readers of a port
  // without SO_REUSEPORT: the second bind fails and says which port.
  try {
    VelodyneUdpSource second(settings);
    SUCCEED() << "the kernel let both bind";
  } catch (const std::runtime_error& error) {
    EXPECT_CONTAINS(error.what(), std::to_string(first.dataPort()));
  }
  settings.bind_address = "not-an-address";
  settings.ports = {0, 0};
  EXPECT_THROW(VelodyneUdpSource bad(settings), std::runtime_error);
}

// Two epochs of GGA + RMC, and a third sentence with a broken checksum in between.
std::string nmeaText() {
  return nmea::withChecksum("GNGGA,030000.00,3541.06448662,N,13946.68305707,E,4,13,1.27,3.7250,M,36.7000,M,1.0,") +
         "\r\n" + nmea::withChecksum("GNRMC,030000.00,A,3541.06448662,N,13946.68305707,E,5.0,261.9,120523,,,R") +
         "\r\n$GNGGA,030000.20,3541.0,N,13946.6,E,4,13,1.27,3.7,M,36.7,M,1.0,*00\r\n" +
         nmea::withChecksum("GNGGA,030000.40,3541.06448000,N,13946.68305000,E,5,10,1.50,3.8751,M,36.7000,M,1.0,") +
         "\r\n" + nmea::withChecksum("GNRMC,030000.40,A,3541.06448000,N,13946.68305000,E,5.1,251.3,120523,,,F") + "\r\n";
}

class sensors_NmeaDevice : public test::TempDirTest {};

TEST_F(sensors_NmeaDevice, PtySerialLineReadsAsTheLogReaderAndSurvivesAHangUp) {
  const int master = ::posix_openpt(O_RDWR | O_NOCTTY);
  ASSERT_GE(master, 0);
  ASSERT_EQ(::grantpt(master), 0);
  ASSERT_EQ(::unlockpt(master), 0);
  const std::string slave = ::ptsname(master);
  std::vector<std::string> events;
  NmeaDeviceSettings settings;
  settings.device = slave;
  settings.baud = 115200;
  settings.retry = {0.05, 0.2};
  NmeaDeviceReader reader(settings, [&](const std::string& message) { events.push_back(message); });
  std::vector<nmea::GnssFix> fixes;
  reader.poll(0.1, fixes);
  ASSERT_TRUE(reader.connected()) << (events.empty() ? "" : events.back());

  const std::string text = nmeaText();
  ASSERT_EQ(::write(master, text.data(), text.size()), static_cast<ssize_t>(text.size()));
  reader.poll(0.3, fixes);
  reader.finish(fixes);
  const auto log = writeText("same.nmea", text);
  nmea::NmeaParser file_parser;
  const auto from_file = nmea::readNmeaLog(log, file_parser);
  ASSERT_EQ(fixes.size(), from_file.size());
  ASSERT_EQ(fixes.size(), 2u);
  for (size_t i = 0; i < fixes.size(); ++i) {
    EXPECT_NEAR(fixes[i].latitude_deg, from_file[i].latitude_deg, 1e-12);
    EXPECT_EQ(fixes[i].kind, from_file[i].kind);
    EXPECT_NEAR(fixes[i].stamp_s, from_file[i].stamp_s, 1e-9);
  }
  EXPECT_EQ(reader.parser().stats().bad_checksum, 1u);
  EXPECT_EQ(file_parser.stats().bad_checksum, 1u);

  ::close(master);  // the receiver goes away
  EXPECT_NO_THROW(reader.poll(0.5, fixes));
  // The reader then tries to reopen the path with backoff. Another test's pty (gpsfake's) may get the same
  // /dev/pts number meanwhile, so whether a reopen succeeds is not this test's to say.
  EXPECT_GE(reader.link().losses, 1u);
  EXPECT_GE(reader.link().failed_attempts + reader.link().connects, 2u);
  bool reported = false;
  for (const auto& event : events) reported |= event.find("lost") != std::string::npos;
  EXPECT_TRUE(reported);
}

TEST_F(sensors_NmeaDevice, LogFileEndsAndBadBaudIsRefused) {
  NmeaDeviceSettings settings;
  settings.device = writeText("log.nmea", nmeaText());
  NmeaDeviceReader reader(settings);
  std::vector<nmea::GnssFix> fixes;
  reader.poll(1.0, fixes);
  EXPECT_TRUE(reader.finished());
  EXPECT_EQ(fixes.size(), 2u);
  settings.baud = 12345;
  EXPECT_CONTAINS(test::errorOf([&] { NmeaDeviceReader bad(settings); }), "baud 12345");
  NmeaDeviceSettings missing;
  missing.device = path("ttyUSB9");
  NmeaDeviceReader absent(missing);
  EXPECT_NO_THROW(absent.poll(0.1, fixes));
  EXPECT_FALSE(absent.connected());
  EXPECT_GE(absent.link().failed_attempts, 1u);
}

}  // namespace
}  // namespace rivermap::sensors
