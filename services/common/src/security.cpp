#include "tritonz/runtime/security.hpp"

#include <openssl/pem.h>
#include <openssl/x509.h>

#include <cstdio>
#include <ctime>
#include <filesystem>
#include <memory>

#include "tritonz/runtime/participant.hpp"

namespace tritonz {

namespace {

std::string utc(const ASN1_TIME* t) {
    std::tm tm{};
    if (ASN1_TIME_to_tm(t, &tm) != 1) return "?";
    char buf[32];
    std::strftime(buf, sizeof(buf), "%Y-%m-%d %H:%M:%S UTC", &tm);
    return buf;
}

using X509Ptr = std::unique_ptr<X509, void (*)(X509*)>;

X509Ptr read_certificate(const std::string& path, const char* what) {
    std::unique_ptr<FILE, int (*)(FILE*)> f(std::fopen(path.c_str(), "r"), &std::fclose);
    if (!f) throw DdsError(std::string(what) + " " + path + " cannot be opened");
    X509Ptr cert(PEM_read_X509(f.get(), nullptr, nullptr, nullptr), &X509_free);
    if (!cert) throw DdsError(std::string(what) + " " + path + " is not a PEM certificate");
    return cert;
}

// Returns when the certificate expires.
std::time_t check_files(const SecurityFiles& files) {
    auto cert = read_certificate(files.certificate, "identity certificate");
    const std::string& path = files.certificate;
    const std::time_t now = std::time(nullptr);
    char clock[32];
    std::strftime(clock, sizeof(clock), "%Y-%m-%d %H:%M:%S UTC", std::gmtime(&now));
    if (X509_cmp_time(X509_get0_notBefore(cert.get()), nullptr) > 0) {
        throw DdsError("identity certificate " + path + " is not valid until " + utc(X509_get0_notBefore(cert.get())) +
                       " and this host's clock says " + clock +
                       ": set the clock (a Pi has no battery clock: NTP over the tether, or `date -s`), or issue keys "
                       "valid from earlier (tritonz keys --not-before)");
    }
    if (X509_cmp_time(X509_get0_notAfter(cert.get()), nullptr) < 0) {
        throw DdsError("identity certificate " + path + " expired on " + utc(X509_get0_notAfter(cert.get())) +
                       " (this host's clock says " + clock + "): issue new keys with tritonz keys");
    }
    // Fast DDS would fail these only as a participant that never authenticates, without a reason.
    const auto ca = read_certificate(files.ca, "CA certificate");
    if (X509_verify(cert.get(), X509_get0_pubkey(ca.get())) != 1) {
        throw DdsError("identity certificate " + path + " is not signed by " + files.ca +
                       ": copy the node's files and ca.pem from one `tritonz keys --out` directory");
    }
    std::unique_ptr<FILE, int (*)(FILE*)> k(std::fopen(files.private_key.c_str(), "r"), &std::fclose);
    std::unique_ptr<EVP_PKEY, void (*)(EVP_PKEY*)> key(k ? PEM_read_PrivateKey(k.get(), nullptr, nullptr, nullptr) : nullptr,
                                                       &EVP_PKEY_free);
    if (!key || X509_check_private_key(cert.get(), key.get()) != 1) {
        throw DdsError("private key " + files.private_key + (key ? " is not the key of " + path : " cannot be read as a PEM key") +
                       ": copy the node's cert.pem and key.pem together from one `tritonz keys --out` directory");
    }
    std::tm tm{};
    ASN1_TIME_to_tm(X509_get0_notAfter(cert.get()), &tm);
    return timegm(&tm);
}

}  // namespace

SecurityFiles SecurityFiles::in(const std::string& keys_dir, const std::string& node) {
    namespace fs = std::filesystem;
    const fs::path d = fs::absolute(keys_dir);
    return {(d / "ca.pem").string(), (d / "governance.p7s").string(), (d / node / "cert.pem").string(),
            (d / node / "key.pem").string(), (d / node / "permissions.p7s").string()};
}

std::time_t check_security(const std::string& keys_dir, const std::string& node) {
    const auto files = SecurityFiles::in(keys_dir, node);
    for (const auto* p : {&files.ca, &files.governance, &files.certificate, &files.private_key, &files.permissions}) {
        if (!std::filesystem::exists(*p)) {
            throw DdsError("security: " + *p + " is missing (TRITONZ_KEYS=" + keys_dir + ", node '" + node +
                           "'): make the keys with `tritonz keys --out DIR` and copy the node's part to this host");
        }
    }
    return check_files(files);
}

void apply_security(eprosima::fastdds::dds::DomainParticipantQos& qos, const std::string& keys_dir,
                    const std::string& node) {
    const auto files = SecurityFiles::in(keys_dir, node);
    check_security(keys_dir, node);
    auto& props = qos.properties().properties();
    const auto add = [&props](const std::string& name, const std::string& value) { props.emplace_back(name, value); };
    add("dds.sec.auth.plugin", "builtin.PKI-DH");
    add("dds.sec.auth.builtin.PKI-DH.identity_ca", "file://" + files.ca);
    add("dds.sec.auth.builtin.PKI-DH.identity_certificate", "file://" + files.certificate);
    add("dds.sec.auth.builtin.PKI-DH.private_key", "file://" + files.private_key);
    add("dds.sec.access.plugin", "builtin.Access-Permissions");
    add("dds.sec.access.builtin.Access-Permissions.permissions_ca", "file://" + files.ca);
    add("dds.sec.access.builtin.Access-Permissions.governance", "file://" + files.governance);
    add("dds.sec.access.builtin.Access-Permissions.permissions", "file://" + files.permissions);
    add("dds.sec.crypto.plugin", "builtin.AES-GCM-GMAC");
}

}  // namespace tritonz
