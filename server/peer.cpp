// Client-disconnect detection for dupin-server (Linux: /proc/self/fd, poll POLLRDHUP).
#include "peer.h"

#include <dirent.h>
#include <poll.h>
#include <sys/socket.h>

#include <cstdlib>
#include <string>

#include "connection.h"

namespace dupin::server {

int find_connection_fd(const httplib::Request& req) {
  DIR* dir = opendir("/proc/self/fd");
  if (!dir) return -1;
  int found = -1;
  while (dirent* e = readdir(dir)) {
    char* end = nullptr;
    long fd = std::strtol(e->d_name, &end, 10);
    if (end == e->d_name || *end) continue;
    sockaddr_storage peer{}, local{};
    socklen_t pl = sizeof peer, ll = sizeof local;
    if (getpeername(static_cast<int>(fd), reinterpret_cast<sockaddr*>(&peer), &pl) != 0) continue;
    if (getsockname(static_cast<int>(fd), reinterpret_cast<sockaddr*>(&local), &ll) != 0) continue;
    int pport = -1, lport = -1;
    std::string paddr = socket_address(peer, &pport);
    socket_address(local, &lport);
    if (pport == req.remote_port && lport == req.local_port && paddr == req.remote_addr) {
      found = static_cast<int>(fd);
      break;
    }
  }
  closedir(dir);
  return found;
}

bool peer_gone(int fd) {
  if (fd < 0) return false;
  pollfd p{fd, static_cast<short>(POLLRDHUP), 0};
  if (poll(&p, 1, 0) <= 0) return false;
  return p.revents & (POLLRDHUP | POLLHUP | POLLERR | POLLNVAL);
}

}  // namespace dupin::server
