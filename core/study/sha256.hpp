// SHA-256 (FIPS 180-4) of a stream of bytes, through OpenSSL's EVP
// interface: a campaign sample's digest of its trajectory.csv. No equation.
#pragma once

#include <string>
#include <string_view>

struct evp_md_ctx_st;

namespace barsim {

class Sha256 {
 public:
  Sha256();
  ~Sha256();
  Sha256(const Sha256&) = delete;
  Sha256& operator=(const Sha256&) = delete;

  void update(std::string_view bytes);
  /// The digest of everything given, as 64 lowercase hex digits; the object is spent.
  std::string hex();

 private:
  evp_md_ctx_st* context_;
};

}  // namespace barsim
