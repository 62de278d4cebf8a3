#pragma once
// Serial ports as NMEA 0183 talks over them: raw 8N1, no flow control, no modem control lines, at one of the
// baud rates termios has. Shared by the GNSS reader and the NMEA output to autopilots.
#include <string>

namespace rivermap::sensors {

/// Whether termios has this rate (4800 .. 921600).
bool isSerialBaud(int baud);
/// Sets `fd` (a tty) to raw 8N1 at `baud`; false with the reason in `why`.
bool configureSerial(int fd, int baud, std::string& why);

}  // namespace rivermap::sensors
