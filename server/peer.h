// Client-disconnect detection for dupin-server: a pipeline whose client has gone is cancelled.
// cpp-httplib 0.11 gives a handler no access to its socket (no is_connection_closed yet), so the
// connection's fd is found by its address pair: the fd stays ours while the handler runs on its
// connection thread. Linux-specific (/proc/self/fd).
#pragma once
#include "http.h"

namespace dupin::server {

//! The fd of the connection `req` arrived on; -1 when none matches.
int find_connection_fd(const httplib::Request& req);

//! The peer closed (or reset) the connection on `fd`; false for fd < 0. A client that half-closes
//! its sending side after the request counts as gone too; HTTP clients do not do that.
bool peer_gone(int fd);

}  // namespace dupin::server
