// s3://bucket/key as an https URL and its signing, from the usual AWS
// environment variables: AWS_ACCESS_KEY_ID, AWS_SECRET_ACCESS_KEY,
// AWS_SESSION_TOKEN (optional), AWS_REGION or AWS_DEFAULT_REGION (default
// us-east-1), AWS_ENDPOINT_URL_S3 or AWS_ENDPOINT_URL (another S3-compatible
// server, addressed path-style: ENDPOINT/bucket/key). Without credentials
// requests go unsigned (a public bucket).
#pragma once
#include <memory>
#include <string>

#include "store/remote/http_client.h"

namespace lw {

struct S3Location {
  std::string url;                          // https://bucket.s3.REGION.amazonaws.com/key, or at the endpoint
  std::shared_ptr<const AwsSigning> aws;  // null without credentials
};

// Throws std::invalid_argument for an s3:// location without a bucket or key.
S3Location resolve_s3_location(const std::string& location);

}  // namespace lw
