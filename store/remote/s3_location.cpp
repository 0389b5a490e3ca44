#include "store/remote/s3_location.h"

#include <cstdlib>
#include <stdexcept>

namespace lw {

namespace {

std::string env(const char* name) {
  const char* v = std::getenv(name);
  return v ? v : "";
}

// Percent-encoding of a key as SigV4's canonical URI wants it ('/' kept).
std::string encode_key(const std::string& key) {
  static const char* hex = "0123456789ABCDEF";
  std::string out;
  for (unsigned char c : key) {
    if (std::isalnum(c) || c == '-' || c == '_' || c == '.' || c == '~' || c == '/') {
      out += static_cast<char>(c);
    } else {
      out += '%';
      out += hex[c >> 4];
      out += hex[c & 15];
    }
  }
  return out;
}

}  // namespace

S3Location resolve_s3_location(const std::string& location) {
  const std::string rest = location.substr(5);  // after "s3://"
  const size_t slash = rest.find('/');
  if (slash == std::string::npos || slash == 0 || slash + 1 >= rest.size())
    throw std::invalid_argument("an S3 location is s3://bucket/key");
  const std::string bucket = rest.substr(0, slash), key = rest.substr(slash + 1);
  std::string region = env("AWS_REGION");
  if (region.empty()) region = env("AWS_DEFAULT_REGION");
  if (region.empty()) region = "us-east-1";
  std::string endpoint = env("AWS_ENDPOINT_URL_S3");
  if (endpoint.empty()) endpoint = env("AWS_ENDPOINT_URL");
  S3Location out;
  if (!endpoint.empty()) {
    while (!endpoint.empty() && endpoint.back() == '/') endpoint.pop_back();
    out.url = endpoint + "/" + bucket + "/" + encode_key(key);
  } else if (bucket.find('.') != std::string::npos) {
    // A dotted bucket does not match the wildcard certificate: path-style.
    out.url = "https://s3." + region + ".amazonaws.com/" + bucket + "/" + encode_key(key);
  } else {
    out.url = "https://" + bucket + ".s3." + region + ".amazonaws.com/" + encode_key(key);
  }
  const std::string id = env("AWS_ACCESS_KEY_ID"), secret = env("AWS_SECRET_ACCESS_KEY");
  if (!id.empty() && !secret.empty()) {
    auto aws = std::make_shared<AwsSigning>();
    aws->region = region;
    aws->access_key = id;
    aws->secret_key = secret;
    aws->session_token = env("AWS_SESSION_TOKEN");
    out.aws = std::move(aws);
  }
  return out;
}

}  // namespace lw
