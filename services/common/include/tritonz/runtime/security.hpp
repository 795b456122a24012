#pragma once
// DDS Security (the OMG plugins built into Debian's Fast DDS: PKI-DH authentication,
// Access-Permissions, AES-GCM-GMAC) from a keys directory made by `tritonz keys`:
//
//   <dir>/ca.pem            the CA: identities and permissions are both signed by it
//   <dir>/governance.p7s    the domain's rules (signed): no unauthenticated participant,
//                           discovery, liveliness and data encrypted, messages signed
//   <dir>/<node>/cert.pem   the node's identity (vehicle, topside, gateway, web)
//   <dir>/<node>/key.pem
//   <dir>/<node>/permissions.p7s   what the node may publish and subscribe (signed)
//
// A host needs only the nodes it runs (the Pi: vehicle and gateway; the topside: topside, web).

#include <fastdds/dds/domain/qos/DomainParticipantQos.hpp>

#include <ctime>
#include <string>
#include <vector>

namespace tritonz {

struct SecurityFiles {
    std::string ca, governance, certificate, private_key, permissions;
    static SecurityFiles in(const std::string& keys_dir, const std::string& node);
};

// Checks `node`'s files in `keys_dir` as apply_security does: each is there, the certificate is
// valid at this host's time, signed by the CA, and the private key is its key. Throws DdsError
// naming the file and what to do; returns when the certificate expires (UTC).
std::time_t check_security(const std::string& keys_dir, const std::string& node);

// Adds the security plugins' properties for `node` to `qos`. Throws DdsError, naming the file and
// what to do, when a file is missing or the node's certificate is not valid at this host's time
// (not yet valid: a clock behind; expired): Fast DDS itself would only fail the participant.
void apply_security(eprosima::fastdds::dds::DomainParticipantQos& qos, const std::string& keys_dir,
                    const std::string& node);

}  // namespace tritonz
