// tritonz keys: the CA, identities and signed permissions for DDS Security (keys_maker.hpp).
#include <ctime>
#include <iomanip>
#include <sstream>

#include "context.hpp"
#include "keys_maker.hpp"

namespace tritonz::cli {

namespace {

// "2027-01-31" or "2027-01-31T12:00:00", UTC.
std::optional<std::time_t> parse_utc(const std::string& s) {
    std::tm tm{};
    std::istringstream in(s);
    in >> std::get_time(&tm, s.size() > 10 ? "%Y-%m-%dT%H:%M:%S" : "%Y-%m-%d");
    if (in.fail()) return std::nullopt;
    return timegm(&tm);
}

}  // namespace

void add_keys(CLI::App& app, Context& ctx) {
    auto r = std::make_shared<KeysRequest>();
    auto not_before = std::make_shared<std::string>();
    auto* cmd = app.add_subcommand("keys", "make DDS Security keys: a CA, an identity per node, signed permissions");
    cmd->add_option("--out", r->out_dir, "directory to write (its CA is reused when there)")->required();
    cmd->add_option("--node", r->nodes, "nodes to issue (default: vehicle topside gateway web)")
        ->check(checks::one_of({"vehicle", "topside", "gateway", "web"}));
    cmd->add_option("--days", r->days, "validity in days")->check(checks::in_range(1, 36500))->capture_default_str();
    cmd->add_option("--not-before", *not_before, "valid from (UTC, YYYY-MM-DD[THH:MM:SS]; default: an hour ago)");
    cmd->callback([&ctx, r, not_before] {
        if (!not_before->empty()) {
            const auto t = parse_utc(*not_before);
            if (!t) {
                usage_fail(ctx, "--not-before '" + *not_before + "' is not YYYY-MM-DD or YYYY-MM-DDTHH:MM:SS");
                return;
            }
            r->not_before = *t;
        }
        try {
            make_keys(*r);
        } catch (const std::exception& e) {
            fail(ctx, e.what());
            return;
        }
        std::cout << "keys in " << r->out_dir << ": ca.pem, governance.p7s";
        for (const auto& n : r->nodes) std::cout << ", " << n << "/";
        std::cout << "\nca.key.pem stays here, on no vehicle. Copy ca.pem, governance.p7s and a host's nodes to it\n"
                     "(the Pi: vehicle/ and gateway/ into /etc/tritonz/keys) and set TRITONZ_KEYS to that directory.\n";
    });
}

}  // namespace tritonz::cli
