// A store location as the viewer shows it: a URL's credentials never reach
// the screen, a screenshot or a log. The password of the userinfo
// (https://user:secret@host/...) becomes "***", and so does the value of a
// query parameter that carries a secret (token, signature, credential, key,
// password: a presigned S3 URL's X-Amz-Signature and X-Amz-Credential).
// Works on any text: an error message that quotes the URL is masked too.
#pragma once
#include <string>

namespace lw::viewer {

std::string mask_credentials(const std::string& text);

// True for "scheme://..." (http, https, s3, ...), false for a path.
bool is_url(const std::string& location);

}  // namespace lw::viewer
