#include "client/sensors/serial_port.hpp"

#include <termios.h>

#include <cerrno>
#include <cstring>

namespace rivermap::sensors {

namespace {
speed_t termiosSpeed(int baud) {
  switch (baud) {
    case 4800: return B4800;
    case 9600: return B9600;
    case 19200: return B19200;
    case 38400: return B38400;
    case 57600: return B57600;
    case 115200: return B115200;
    case 230400: return B230400;
    case 460800: return B460800;
    case 921600: return B921600;
    default: return B0;
  }
}
}  // namespace

bool isSerialBaud(int baud) { return termiosSpeed(baud) != B0; }

// Raw 8N1, no flow control, no modem control lines: receivers send plain lines and ignore DTR.
bool configureSerial(int fd, int baud, std::string& why) {
  termios tty{};
  if (tcgetattr(fd, &tty) != 0) return why = std::strerror(errno), false;
  cfmakeraw(&tty);
  tty.c_cflag |= CLOCAL | CREAD;
  tty.c_cflag &= ~(CSTOPB | PARENB | CRTSCTS);
  tty.c_cc[VMIN] = 0;
  tty.c_cc[VTIME] = 0;
  cfsetispeed(&tty, termiosSpeed(baud));
  cfsetospeed(&tty, termiosSpeed(baud));
  if (tcsetattr(fd, TCSANOW, &tty) != 0) return why = std::strerror(errno), false;
  return true;
}

}  // namespace rivermap::sensors
