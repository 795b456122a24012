#include "keys_maker.hpp"

#include <fmt/format.h>
#include <openssl/err.h>
#include <openssl/evp.h>
#include <openssl/pem.h>
#include <openssl/pkcs7.h>
#include <openssl/rand.h>
#include <openssl/x509.h>
#include <openssl/x509v3.h>
#include <sys/stat.h>

#include <filesystem>
#include <fstream>
#include <memory>
#include <stdexcept>

#include "tritonz/runtime/topic_registry.hpp"

namespace tritonz::cli {

namespace {

namespace fs = std::filesystem;

template <class T, void (*Free)(T*)>
using Owned = std::unique_ptr<T, decltype([](T* p) { Free(p); })>;
using Key = Owned<EVP_PKEY, EVP_PKEY_free>;
using Cert = Owned<X509, X509_free>;
using Bio = Owned<BIO, BIO_free_all>;

[[noreturn]] void fail(const std::string& what) {
    char buf[256];
    ERR_error_string_n(ERR_get_error(), buf, sizeof(buf));
    throw std::runtime_error(what + ": " + buf);
}

std::string iso(std::time_t t) {
    std::tm tm{};
    gmtime_r(&t, &tm);
    char buf[32];
    std::strftime(buf, sizeof(buf), "%Y-%m-%dT%H:%M:%S", &tm);
    return buf;
}

Key new_key() {
    // ECDSA P-256: what the PKI-DH plugin signs handshakes with, and cheap on a Pi.
    Key k(EVP_EC_gen("P-256"));
    if (!k) fail("cannot make a P-256 key");
    return k;
}

void add_ext(X509* cert, X509* issuer, int nid, const char* value) {
    X509V3_CTX ctx;
    X509V3_set_ctx_nodb(&ctx);
    X509V3_set_ctx(&ctx, issuer, cert, nullptr, nullptr, 0);
    Owned<X509_EXTENSION, X509_EXTENSION_free> ext(X509V3_EXT_conf_nid(nullptr, &ctx, nid, value));
    if (!ext || X509_add_ext(cert, ext.get(), -1) != 1) fail(std::string("cannot add extension ") + value);
}

// A certificate for `key` named CN=<cn>, O=TritonZ, signed by issuer (self-signed when null).
Cert new_cert(const std::string& cn, EVP_PKEY* key, X509* issuer, EVP_PKEY* issuer_key, std::time_t from, int days) {
    Cert c(X509_new());
    X509_set_version(c.get(), 2);
    unsigned char serial[16];
    RAND_bytes(serial, sizeof(serial));
    serial[0] &= 0x7f;
    Owned<BIGNUM, BN_free> bn(BN_bin2bn(serial, sizeof(serial), nullptr));
    BN_to_ASN1_INTEGER(bn.get(), X509_get_serialNumber(c.get()));
    ASN1_TIME_set(X509_getm_notBefore(c.get()), from);
    ASN1_TIME_adj(X509_getm_notAfter(c.get()), from, days, 0);
    X509_NAME* name = X509_get_subject_name(c.get());
    X509_NAME_add_entry_by_txt(name, "O", MBSTRING_ASC, reinterpret_cast<const unsigned char*>("TritonZ"), -1, -1, 0);
    X509_NAME_add_entry_by_txt(name, "CN", MBSTRING_ASC, reinterpret_cast<const unsigned char*>(cn.c_str()), -1, -1, 0);
    X509_set_issuer_name(c.get(), issuer ? X509_get_subject_name(issuer) : name);
    X509_set_pubkey(c.get(), key);
    X509* signer = issuer ? issuer : c.get();
    if (issuer == nullptr) {
        add_ext(c.get(), signer, NID_basic_constraints, "critical,CA:TRUE");
        add_ext(c.get(), signer, NID_key_usage, "critical,keyCertSign,cRLSign,digitalSignature");
    } else {
        add_ext(c.get(), signer, NID_basic_constraints, "critical,CA:FALSE");
        add_ext(c.get(), signer, NID_key_usage, "critical,digitalSignature,keyAgreement");
    }
    if (X509_sign(c.get(), issuer_key ? issuer_key : key, EVP_sha256()) == 0) fail("cannot sign the certificate of " + cn);
    return c;
}

void write_file(const fs::path& p, const std::string& data, fs::perms perms) {
    std::ofstream f(p, std::ios::binary | std::ios::trunc);
    if (!f || !(f << data)) throw std::runtime_error("cannot write " + p.string());
    f.close();
    fs::permissions(p, perms);
}

// What was written to a memory BIO.
std::string contents(BIO* b) {
    char* data = nullptr;
    const long n = BIO_get_mem_data(b, &data);
    return std::string(data, static_cast<std::size_t>(n));
}

std::string pem(X509* c) {
    Bio b(BIO_new(BIO_s_mem()));
    PEM_write_bio_X509(b.get(), c);
    return contents(b.get());
}

std::string pem(EVP_PKEY* k) {
    Bio b(BIO_new(BIO_s_mem()));
    PEM_write_bio_PrivateKey(b.get(), k, nullptr, nullptr, 0, nullptr, nullptr);
    return contents(b.get());
}

// S/MIME, signed by the CA, as the Access-Permissions plugin reads governance and permissions.
std::string smime_sign(const std::string& text, X509* ca, EVP_PKEY* ca_key) {
    Bio in(BIO_new_mem_buf(text.data(), static_cast<int>(text.size())));
    const int flags = PKCS7_DETACHED | PKCS7_TEXT;
    Owned<PKCS7, PKCS7_free> p7(PKCS7_sign(ca, ca_key, nullptr, in.get(), flags));
    if (!p7) fail("cannot sign");
    Bio again(BIO_new_mem_buf(text.data(), static_cast<int>(text.size())));
    Bio out(BIO_new(BIO_s_mem()));
    if (SMIME_write_PKCS7(out.get(), p7.get(), again.get(), flags) != 1) fail("cannot write S/MIME");
    return contents(out.get());
}

Key read_key(const fs::path& p) {
    Bio b(BIO_new_file(p.c_str(), "r"));
    if (!b) fail("cannot open " + p.string());
    Key k(PEM_read_bio_PrivateKey(b.get(), nullptr, nullptr, nullptr));
    if (!k) fail("cannot read the key " + p.string());
    return k;
}

Cert read_cert(const fs::path& p) {
    Bio b(BIO_new_file(p.c_str(), "r"));
    if (!b) fail("cannot open " + p.string());
    Cert c(PEM_read_bio_X509(b.get(), nullptr, nullptr, nullptr));
    if (!c) fail("cannot read the certificate " + p.string());
    return c;
}

}  // namespace

std::vector<std::string> publishable_topics(const std::string& node) {
    std::vector<std::string> out;
    const bool pilot = node == "topside" || node == "web" || node == "gateway";
    for (const auto& t : all_topics()) {
        const bool gateway_own = node == "gateway" && (t->name() == "gateway/link" || t->name() == "system/health");
        if ((t->writers() == Writers::Vehicle && node == "vehicle") || (t->writers() == Writers::Pilot && pilot) ||
            gateway_own) {
            out.emplace_back(t->name());
        }
    }
    return out;
}

std::string governance_xml() {
    // Any domain; no participant without a valid identity; discovery, liveliness, topic metadata
    // and data encrypted, every RTPS message signed (the rules SROS 2 ships by default).
    return R"(<?xml version="1.0" encoding="UTF-8"?>
<dds xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance"
     xsi:noNamespaceSchemaLocation="http://www.omg.org/spec/DDS-SECURITY/20170901/omg_shared_ca_governance.xsd">
  <domain_access_rules>
    <domain_rule>
      <domains><id_range><min>0</min><max>232</max></id_range></domains>
      <allow_unauthenticated_participants>false</allow_unauthenticated_participants>
      <enable_join_access_control>true</enable_join_access_control>
      <discovery_protection_kind>ENCRYPT</discovery_protection_kind>
      <liveliness_protection_kind>ENCRYPT</liveliness_protection_kind>
      <rtps_protection_kind>SIGN</rtps_protection_kind>
      <topic_access_rules>
        <topic_rule>
          <topic_expression>*</topic_expression>
          <enable_discovery_protection>true</enable_discovery_protection>
          <enable_liveliness_protection>true</enable_liveliness_protection>
          <enable_read_access_control>true</enable_read_access_control>
          <enable_write_access_control>true</enable_write_access_control>
          <metadata_protection_kind>ENCRYPT</metadata_protection_kind>
          <data_protection_kind>ENCRYPT</data_protection_kind>
        </topic_rule>
      </topic_access_rules>
    </domain_rule>
  </domain_access_rules>
</dds>
)";
}

std::string permissions_xml(const std::string& node, std::time_t not_before, std::time_t not_after) {
    std::string topics;
    for (const auto& t : publishable_topics(node)) {
        topics += fmt::format("            <topic>{}</topic>\n", t);
    }
    // Partitions "*": every vehicle's partition (tritonz/<vehicle>); the domain and the keys are
    // what separate one vehicle from another.
    return fmt::format(R"(<?xml version="1.0" encoding="UTF-8"?>
<dds xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance"
     xsi:noNamespaceSchemaLocation="http://www.omg.org/spec/DDS-SECURITY/20170901/omg_shared_ca_permissions.xsd">
  <permissions>
    <grant name="{0}">
      <subject_name>CN={0},O=TritonZ</subject_name>
      <validity><not_before>{1}</not_before><not_after>{2}</not_after></validity>
      <allow_rule>
        <domains><id_range><min>0</min><max>232</max></id_range></domains>
        <publish>
          <topics>
{3}          </topics>
          <partitions><partition>*</partition></partitions>
        </publish>
        <subscribe>
          <topics><topic>*</topic></topics>
          <partitions><partition>*</partition></partitions>
        </subscribe>
      </allow_rule>
      <default>DENY</default>
    </grant>
  </permissions>
</dds>
)",
                       node, iso(not_before), iso(not_after), topics);
}

void make_keys(const KeysRequest& r) {
    const fs::path dir(r.out_dir);
    fs::create_directories(dir);
    const std::time_t from = r.not_before != 0 ? r.not_before : std::time(nullptr) - 3600;
    const std::time_t until = from + static_cast<std::time_t>(r.days) * 86400;
    const auto secret = fs::perms::owner_read | fs::perms::owner_write;
    const auto shared = secret | fs::perms::group_read | fs::perms::others_read;
    const fs::path ca_key_path = dir / "ca.key.pem";
    Key ca_key;
    Cert ca;
    if (fs::exists(ca_key_path) && fs::exists(dir / "ca.pem")) {
        ca_key = read_key(ca_key_path);  // new nodes under the CA every host already trusts
        ca = read_cert(dir / "ca.pem");
    } else {
        ca_key = new_key();
        ca = new_cert("TritonZ CA", ca_key.get(), nullptr, nullptr, from, r.days + 365);
        write_file(ca_key_path, pem(ca_key.get()), secret);
        write_file(dir / "ca.pem", pem(ca.get()), shared);
    }
    write_file(dir / "governance.p7s", smime_sign(governance_xml(), ca.get(), ca_key.get()), shared);
    for (const auto& node : r.nodes) {
        if (node != "vehicle" && node != "topside" && node != "gateway" && node != "web") {
            throw std::runtime_error("unknown node '" + node + "': vehicle, topside, gateway or web");
        }
        const fs::path nd = dir / node;
        fs::create_directories(nd);
        Key k = new_key();
        Cert c = new_cert(node, k.get(), ca.get(), ca_key.get(), from, r.days);
        write_file(nd / "key.pem", pem(k.get()), secret);
        write_file(nd / "cert.pem", pem(c.get()), shared);
        write_file(nd / "permissions.p7s", smime_sign(permissions_xml(node, from, until), ca.get(), ca_key.get()), shared);
    }
}

}  // namespace tritonz::cli
