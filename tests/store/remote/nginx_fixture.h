// A real nginx for the remote-store tests, on 127.0.0.1 only: started in a
// temporary folder with free ports, stopped (and the folder removed) by the
// destructor. One process, several servers:
//   http()   HTTP/1.1     h2c()  HTTP/2 with prior knowledge   https()  TLS, HTTP/2 by ALPN
//   other()  HTTP/1.1 on another port, the target of cross-origin redirects
// and locations on every server over the same folder (root()):
//   /f/NAME        the file, plain static serving with ranges
//   /slow/NAME     the same after ngx.sleep(0.05) (latency per request)
//   /flaky/NAME    503 (Retry-After: 0) on 10% of requests
//   /later/NAME    503 with Retry-After as an HTTP-date 2 s ahead, on the first request for NAME per server
//   /cut/NAME      a Lua range server that cuts 30% of bodies short, then drops the connection
//   /badrange/NAME a Lua range server whose Content-Range is off by one
//   /norange/NAME  ignores Range (200, the whole file)
//   /away/NAME     302 to other()'s /f/NAME       /here/NAME  302 to /f/NAME (same origin)
//   /bucket/KEY    the file KEY (S3 path-style at an endpoint)
// The access log records, per request, the fields of AccessLine. The HTTPS
// certificate is signed by a CA made here (ca_file()); nothing else trusts it.
// Throws std::runtime_error with a clear message if nginx or openssl is missing.
#pragma once
#include <string>
#include <vector>

namespace lw::test {

struct AccessLine {
  int port = 0;
  std::string method, uri, range, status, protocol;  // range "-" when none
  long long bytes = 0;
  std::string authorization, if_match, amz_date, amz_sha256, host;  // "-" when absent
};

class NginxFixture {
 public:
  NginxFixture();
  ~NginxFixture();
  NginxFixture(const NginxFixture&) = delete;
  NginxFixture& operator=(const NginxFixture&) = delete;

  const std::string& root() const { return root_; }  // the served folder
  const std::string& ca_file() const { return ca_; }
  std::string http(const std::string& path) const { return "http://127.0.0.1:" + std::to_string(http_) + path; }
  std::string h2c(const std::string& path) const { return "http://127.0.0.1:" + std::to_string(h2c_) + path; }
  std::string https(const std::string& path) const { return "https://localhost:" + std::to_string(https_) + path; }
  std::string other(const std::string& path) const { return "http://127.0.0.1:" + std::to_string(other_) + path; }
  int http_port() const { return http_; }
  int other_port() const { return other_; }

  // Every request logged so far (nginx writes its log as each one ends).
  std::vector<AccessLine> access_log() const;
  // Forgets the log so far (for counting what one step costs).
  void clear_log() const;

 private:
  std::string dir_, root_, ca_;
  int http_ = 0, h2c_ = 0, https_ = 0, other_ = 0;
  int pid_ = -1;
};

}  // namespace lw::test
