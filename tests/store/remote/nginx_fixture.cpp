#include "tests/store/remote/nginx_fixture.h"

#include <netinet/in.h>
#include <signal.h>
#include <sys/socket.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <thread>

namespace lw::test {

namespace fs = std::filesystem;

namespace {

int free_port() {
  const int s = ::socket(AF_INET, SOCK_STREAM, 0);
  sockaddr_in a{};
  a.sin_family = AF_INET;
  a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  a.sin_port = 0;
  socklen_t len = sizeof a;
  if (::bind(s, reinterpret_cast<sockaddr*>(&a), sizeof a) != 0 ||
      ::getsockname(s, reinterpret_cast<sockaddr*>(&a), &len) != 0) {
    ::close(s);
    throw std::runtime_error("no free port on 127.0.0.1");
  }
  ::close(s);
  return ntohs(a.sin_port);
}

void run(const std::string& command) {
  if (std::system((command + " >/dev/null 2>&1").c_str()) != 0) throw std::runtime_error("failed: " + command);
}

bool port_open(int port) {
  const int s = ::socket(AF_INET, SOCK_STREAM, 0);
  sockaddr_in a{};
  a.sin_family = AF_INET;
  a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  a.sin_port = htons(static_cast<uint16_t>(port));
  const bool ok = ::connect(s, reinterpret_cast<sockaddr*>(&a), sizeof a) == 0;
  ::close(s);
  return ok;
}

std::string find_module(const std::string& name) {
  for (const char* d : {"/usr/lib/nginx/modules/", "/usr/share/nginx/modules/"})
    if (fs::exists(std::string(d) + name)) return std::string(d) + name;
  throw std::runtime_error("nginx module " + name + " not found: install libnginx-mod-http-lua (tools/install_deps.sh)");
}

// A range server in Lua for the faults static serving cannot make.
// mode "cut": 30% of bodies stop halfway and the connection drops;
// mode "badrange": the Content-Range says one byte later than sent.
std::string lua_range_server(const std::string& mode) {
  return R"LUA(
      content_by_lua_block {
        local path = ngx.var.document_root .. "/" .. ngx.var.name
        local f = io.open(path, "rb")
        if not f then return ngx.exit(404) end
        local size = f:seek("end")
        local r = ngx.var.http_range or ""
        local a, b = r:match("bytes=(%d*)-(%d*)")
        if a == nil then f:close(); return ngx.exit(400) end
        if a == "" then a = math.max(0, size - tonumber(b)); b = size - 1
        else a = tonumber(a); b = (b == "") and size - 1 or math.min(tonumber(b), size - 1) end
        f:seek("set", a)
        local body = f:read(b - a + 1) or ""
        f:close()
        ngx.status = 206
        ngx.header["Content-Length"] = #body
        ngx.header["ETag"] = "\"fixed\""
)LUA" + std::string(mode == "badrange" ? R"LUA(        ngx.header["Content-Range"] = "bytes " .. (a + 1) .. "-" .. (b + 1) .. "/" .. size
        ngx.print(body)
)LUA"
                                     : R"LUA(        ngx.header["Content-Range"] = "bytes " .. a .. "-" .. b .. "/" .. size
        if math.random() < 0.3 and #body > 1 then
          ngx.print(body:sub(1, math.floor(#body / 2)))
          ngx.flush(true)
          return ngx.exit(ngx.ERROR)
        end
        ngx.print(body)
)LUA") + R"LUA(      }
)LUA";
}

std::string locations(int other_port) {
  std::string s = R"(
    location /f/ { alias ROOT/; }
    location /bucket/ { alias ROOT/; }
    location /slow/ { alias ROOT/; access_by_lua_block { ngx.sleep(0.05) } }
    location /flaky/ {
      alias ROOT/;
      access_by_lua_block {
        if math.random() < 0.1 then ngx.header["Retry-After"] = "0"; return ngx.exit(503) end
      }
    }
    location /later/ {
      alias ROOT/;
      access_by_lua_block {
        if not ngx.shared.later:get(ngx.var.uri) then
          ngx.shared.later:set(ngx.var.uri, true)
          ngx.header["Retry-After"] = ngx.http_time(ngx.time() + 2)
          return ngx.exit(503)
        end
      }
    }
    location /norange/ { alias ROOT/; max_ranges 0; }
    location ~ ^/away/(?<name>.+)$ { return 302 http://127.0.0.1:OTHER/f/$name; }
    location ~ ^/here/(?<name>.+)$ { return 302 /f/$name; }
    location ~ ^/cut/(?<name>.+)$ {
CUT    }
    location ~ ^/badrange/(?<name>.+)$ {
BADRANGE    }
)";
  const auto replace = [&](const std::string& from, const std::string& to) {
    for (size_t at; (at = s.find(from)) != std::string::npos;) s.replace(at, from.size(), to);
  };
  replace("OTHER", std::to_string(other_port));
  replace("CUT", lua_range_server("cut"));
  replace("BADRANGE", lua_range_server("badrange"));
  return s;
}

}  // namespace

NginxFixture::NginxFixture() {
  for (const char* tool : {"nginx", "openssl"})
    if (std::system((std::string("command -v ") + tool + " >/dev/null 2>&1").c_str()) != 0 &&
        !fs::exists(std::string("/usr/sbin/") + tool))
      throw std::runtime_error(std::string(tool) + " is not installed (tools/install_deps.sh installs it)");
  const std::string nginx = fs::exists("/usr/sbin/nginx") ? "/usr/sbin/nginx" : "nginx";
  const std::string ndk = find_module("ndk_http_module.so"), lua = find_module("ngx_http_lua_module.so");
  char tmpl[] = "/tmp/lenswave-nginx-XXXXXX";
  if (!::mkdtemp(tmpl)) throw std::runtime_error("cannot make a temporary folder");
  dir_ = tmpl;
  root_ = dir_ + "/root";
  fs::create_directories(root_);
  fs::create_directories(dir_ + "/logs");
  // A CA, and a certificate for localhost and 127.0.0.1 signed by it.
  ca_ = dir_ + "/ca.pem";
  const std::string d = dir_;
  run("openssl req -x509 -newkey ec -pkeyopt ec_paramgen_curve:prime256v1 -nodes -days 2 -subj /CN=lenswave-test-ca -keyout " + d + "/ca.key -out " + ca_);
  std::ofstream(d + "/ext.cnf") << "subjectAltName=DNS:localhost,IP:127.0.0.1\n";
  run("openssl req -newkey ec -pkeyopt ec_paramgen_curve:prime256v1 -nodes -subj /CN=localhost -keyout " + d + "/server.key -out " + d + "/server.csr");
  run("openssl x509 -req -in " + d + "/server.csr -CA " + ca_ + " -CAkey " + d + "/ca.key -CAcreateserial -days 2 -extfile " +
      d + "/ext.cnf -out " + d + "/server.pem");
  http_ = free_port();
  h2c_ = free_port();
  https_ = free_port();
  other_ = free_port();
  std::string loc = locations(other_);
  for (size_t at; (at = loc.find("ROOT")) != std::string::npos;) loc.replace(at, 4, root_);
  std::ofstream conf(d + "/nginx.conf");
  conf << "load_module " << ndk << ";\nload_module " << lua << ";\n"
       << (::geteuid() == 0 ? "user root;\n" : "") << "worker_processes 1;\npid " << d << "/nginx.pid;\n"
       << "error_log " << d << "/logs/error.log warn;\n"
       << "events { worker_connections 256; }\n"
       << "http {\n"
       << "  log_format lw '$server_port|$request_method|$uri|$http_range|$status|$body_bytes_sent|$server_protocol|"
          "$http_authorization|$http_if_match|$http_x_amz_date|$http_x_amz_content_sha256|$http_host';\n"
       << "  access_log " << d << "/logs/access.log lw;\n"
       << "  client_body_temp_path " << d << "/tmp; proxy_temp_path " << d << "/tmp; fastcgi_temp_path " << d
       << "/tmp; uwsgi_temp_path " << d << "/tmp; scgi_temp_path " << d << "/tmp;\n"
       << "  lua_package_path '" << d << "/?.lua;;';\n"
       << "  keepalive_requests 100000;\n"
       << "  lua_shared_dict later 1m;\n"
       << "  root " << root_ << ";\n"
       << "  server { listen 127.0.0.1:" << http_ << ";" << loc << "  }\n"
       << "  server { listen 127.0.0.1:" << h2c_ << " http2;" << loc << "  }\n"
       << "  server { listen 127.0.0.1:" << https_ << " ssl http2; ssl_certificate " << d
       << "/server.pem; ssl_certificate_key " << d << "/server.key;" << loc << "  }\n"
       << "  server { listen 127.0.0.1:" << other_ << ";" << loc << "  }\n"
       << "}\n";
  conf.close();
  fs::create_directories(d + "/tmp");
  pid_ = ::fork();
  if (pid_ == 0) {
    ::execl(nginx.c_str(), "nginx", "-p", d.c_str(), "-c", (d + "/nginx.conf").c_str(), "-g", "daemon off;",
            static_cast<char*>(nullptr));
    ::_exit(127);
  }
  for (int i = 0; i < 200; ++i) {
    if (port_open(http_) && port_open(h2c_) && port_open(https_) && port_open(other_)) return;
    int status = 0;
    if (::waitpid(pid_, &status, WNOHANG) == pid_) {
      std::ifstream err(d + "/logs/error.log");
      std::stringstream ss;
      ss << err.rdbuf();
      pid_ = -1;
      throw std::runtime_error("nginx did not start: " + ss.str());
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(25));
  }
  throw std::runtime_error("nginx did not open its ports");
}

NginxFixture::~NginxFixture() {
  if (pid_ > 0) {
    ::kill(pid_, SIGTERM);
    int status = 0;
    ::waitpid(pid_, &status, 0);
  }
  std::error_code ec;
  fs::remove_all(dir_, ec);
}

std::vector<AccessLine> NginxFixture::access_log() const {
  // nginx logs a request after sending its response, so the client may have
  // it first: wait until the log has stopped growing for 100 ms.
  const std::string path = dir_ + "/logs/access.log";
  std::error_code ec;
  uintmax_t last = fs::file_size(path, ec);
  for (int quiet = 0, i = 0; quiet < 4 && i < 80; ++i) {
    std::this_thread::sleep_for(std::chrono::milliseconds(25));
    const uintmax_t now = fs::file_size(path, ec);
    quiet = now == last ? quiet + 1 : 0;
    last = now;
  }
  std::vector<AccessLine> out;
  std::ifstream in(dir_ + "/logs/access.log");
  std::string line;
  while (std::getline(in, line)) {
    std::vector<std::string> f;
    std::stringstream ss(line);
    for (std::string item; std::getline(ss, item, '|');) f.push_back(item);
    if (f.size() < 12) continue;
    AccessLine a;
    a.port = std::atoi(f[0].c_str());
    a.method = f[1];
    a.uri = f[2];
    a.range = f[3];
    a.status = f[4];
    a.bytes = std::atoll(f[5].c_str());
    a.protocol = f[6];
    a.authorization = f[7];
    a.if_match = f[8];
    a.amz_date = f[9];
    a.amz_sha256 = f[10];
    a.host = f[11];
    out.push_back(a);
  }
  return out;
}

void NginxFixture::clear_log() const {
  std::ofstream(dir_ + "/logs/access.log", std::ios::trunc);
}

}  // namespace lw::test
