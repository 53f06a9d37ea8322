// A self-signed certificate and key for 127.0.0.1, made with OpenSSL's API at test time (no `openssl`
// command needed), written as PEM files for the TLS tests.
#pragma once
#include <openssl/evp.h>
#include <openssl/pem.h>
#include <openssl/x509.h>

#include <cstdio>
#include <filesystem>
#include <stdexcept>

namespace st::testing {

inline void WriteSelfSignedCert(const std::filesystem::path& cert_pem, const std::filesystem::path& key_pem) {
  EVP_PKEY* key = EVP_EC_gen("P-256");
  if (!key) throw std::runtime_error("EVP_EC_gen failed");
  X509* x = X509_new();
  X509_set_version(x, 2);
  ASN1_INTEGER_set(X509_get_serialNumber(x), 1);
  X509_gmtime_adj(X509_getm_notBefore(x), -60);
  X509_gmtime_adj(X509_getm_notAfter(x), 24 * 3600);
  X509_set_pubkey(x, key);
  X509_NAME* name = X509_get_subject_name(x);
  X509_NAME_add_entry_by_txt(name, "CN", MBSTRING_ASC, reinterpret_cast<const unsigned char*>("127.0.0.1"), -1, -1, 0);
  X509_set_issuer_name(x, name);
  const bool signed_ok = X509_sign(x, key, EVP_sha256()) > 0;
  std::FILE* c = std::fopen(cert_pem.c_str(), "wb");
  std::FILE* k = std::fopen(key_pem.c_str(), "wb");
  const bool ok = signed_ok && c && k && PEM_write_X509(c, x) == 1 &&
                  PEM_write_PrivateKey(k, key, nullptr, nullptr, 0, nullptr, nullptr) == 1;
  if (c) std::fclose(c);
  if (k) std::fclose(k);
  X509_free(x);
  EVP_PKEY_free(key);
  if (!ok) throw std::runtime_error("cannot write a self-signed certificate");
}

}  // namespace st::testing
