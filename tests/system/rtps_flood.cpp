// tritonz-rtps-flood: throws mutated copies of recorded RTPS datagrams at a domain's discovery
// and user ports on this host, as an attacker on the tether would. Test tool, not installed.
//
//   tritonz-rtps-flood --corpus DIR --domain D [--count N] [--rate PER_S] [--seed S]
//
// Mutations: bit flips, byte runs, truncation, submessage length and id edits, 16-bit edits where
// parameter ids and lengths sit, and Fast DDS's statistics submessage followed by another one
// (the shape that aborts Debian's Fast DDS 2.9.1), which is also sent first, unmutated.
#include <arpa/inet.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <unistd.h>

#include <CLI/CLI.hpp>

#include <array>
#include <chrono>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <random>
#include <string>
#include <thread>
#include <vector>

namespace {

using Bytes = std::vector<std::uint8_t>;

enum Mutation { BitFlips, ByteRun, Truncate, SubmessageLength, SubmessageId, ParameterEdit, StatisticsNotLast, kMutations };
constexpr std::array<const char*, kMutations> kNames{"bit flips", "byte run", "truncation", "submessage length",
                                                     "submessage id", "parameter edit", "statistics not last"};

// Offsets of the submessage headers, following lengths as a receiver would.
std::vector<std::size_t> submessages(const Bytes& d) {
    std::vector<std::size_t> out;
    std::size_t pos = 20;
    while (pos + 4 <= d.size()) {
        out.push_back(pos);
        const bool le = (d[pos + 1] & 1) != 0;
        const std::size_t len = le ? d[pos + 2] | (d[pos + 3] << 8) : (d[pos + 2] << 8) | d[pos + 3];
        if (len == 0) break;
        pos += 4 + ((len + 3) & ~std::size_t{3});
    }
    return out;
}

Bytes statistics_not_last(Bytes d) {
    // A statistics submessage of its exact size (56 bytes), then a PAD after it.
    d[6] = 0x01;
    d[7] = 0x0f;
    d.insert(d.end(), {0x80, 0x01, 56, 0});
    d.resize(d.size() + 56, 0);
    d.insert(d.end(), {0x01, 0x01, 4, 0, 0, 0, 0, 0});
    return d;
}

Bytes mutate(Bytes d, Mutation m, std::mt19937& rng) {
    auto pick = [&](std::size_t lo, std::size_t hi) { return std::uniform_int_distribution<std::size_t>(lo, hi)(rng); };
    if (d.size() < 24) return d;
    const auto subs = submessages(d);
    switch (m) {
        case BitFlips:
            for (std::size_t i = 0, n = pick(1, 8); i < n; ++i) {
                d[pick(20, d.size() - 1)] ^= static_cast<std::uint8_t>(1u << pick(0, 7));
            }
            break;
        case ByteRun: {
            const std::size_t at = pick(20, d.size() - 1), n = std::min(pick(1, 16), d.size() - at);
            const std::uint8_t v = std::array<std::uint8_t, 3>{0x00, 0xff, static_cast<std::uint8_t>(rng())}[pick(0, 2)];
            for (std::size_t i = 0; i < n; ++i) d[at + i] = v;
            break;
        }
        case Truncate:
            d.resize(pick(20, d.size() - 1));
            break;
        case SubmessageLength: {
            if (subs.empty()) break;
            const std::size_t at = subs[pick(0, subs.size() - 1)];
            const std::uint16_t v = std::array<std::uint16_t, 4>{0, 0xffff, static_cast<std::uint16_t>(rng()),
                                                                 static_cast<std::uint16_t>(d[at + 2] + pick(1, 8))}[pick(0, 3)];
            d[at + 2] = static_cast<std::uint8_t>(v);
            d[at + 3] = static_cast<std::uint8_t>(v >> 8);
            break;
        }
        case SubmessageId: {
            if (subs.empty()) break;
            constexpr std::array<std::uint8_t, 10> ids{0x01, 0x06, 0x07, 0x08, 0x09, 0x0e, 0x12, 0x15, 0x16, 0x80};
            d[subs[pick(0, subs.size() - 1)]] = ids[pick(0, ids.size() - 1)];
            break;
        }
        case ParameterEdit: {
            // Parameter ids and lengths are 16-bit values at 4-byte-aligned offsets.
            const std::size_t at = (pick(24, d.size() - 2) & ~std::size_t{3}) + 2 * pick(0, 1);
            if (at + 2 > d.size()) break;
            const std::uint16_t v = std::array<std::uint16_t, 4>{0, 0xffff, static_cast<std::uint16_t>(rng()), 0x0001}[pick(0, 3)];
            d[at] = static_cast<std::uint8_t>(v);
            d[at + 1] = static_cast<std::uint8_t>(v >> 8);
            break;
        }
        case StatisticsNotLast:
            d = statistics_not_last(std::move(d));
            break;
        case kMutations:
            break;
    }
    return d;
}

}  // namespace

int main(int argc, char** argv) {
    CLI::App app{"throw mutated RTPS datagrams at a domain's ports on this host"};
    std::string corpus;
    int domain = 0;
    long count = 20000;
    double rate = 10000;
    unsigned seed = 1;
    app.add_option("--corpus", corpus, "directory of recorded datagrams")->required()->check(CLI::ExistingDirectory);
    app.add_option("--domain", domain, "DDS domain id")->required()->check(CLI::Range(0, 232));
    app.add_option("--count", count, "datagrams to send")->check(CLI::PositiveNumber);
    app.add_option("--rate", rate, "datagrams per second")->check(CLI::Range(1.0, 50000.0));
    app.add_option("--seed", seed, "random seed (the same seed sends the same datagrams)");
    CLI11_PARSE(app, argc, argv);

    std::vector<Bytes> seeds;
    for (const auto& e : std::filesystem::directory_iterator(corpus)) {
        std::ifstream in(e.path(), std::ios::binary);
        seeds.emplace_back(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
    }
    if (seeds.empty()) {
        std::fprintf(stderr, "tritonz-rtps-flood: no datagrams in %s\n", corpus.c_str());
        return 1;
    }
    const int fd = socket(AF_INET, SOCK_DGRAM, 0);
    if (fd < 0) {
        std::perror("socket");
        return 1;
    }
    // RTPS ports (9.6.1.1): PB 7400, DG 250, PG 2; multicast metatraffic +0, unicast metatraffic
    // +10 + 2 * participant id, user unicast +11 + 2 * participant id.
    std::vector<sockaddr_in> targets;
    auto add = [&](const char* ip, int port) {
        sockaddr_in a{};
        a.sin_family = AF_INET;
        a.sin_port = htons(static_cast<std::uint16_t>(port));
        inet_pton(AF_INET, ip, &a.sin_addr);
        targets.push_back(a);
    };
    const int base = 7400 + 250 * domain;
    add("239.255.0.1", base);
    for (int pid = 0; pid < 8; ++pid) {
        add("127.0.0.1", base + 10 + 2 * pid);
        add("127.0.0.1", base + 11 + 2 * pid);
    }

    std::mt19937 rng(seed);
    std::array<long, kMutations> sent{};
    const auto period = std::chrono::duration<double>(1.0 / rate);
    const auto start = std::chrono::steady_clock::now();
    for (long i = 0; i < count; ++i) {
        const Bytes& base_datagram = seeds[rng() % seeds.size()];
        // The known killer first, to every port; then a random mutation each.
        const auto m = i < static_cast<long>(targets.size()) ? StatisticsNotLast : static_cast<Mutation>(rng() % kMutations);
        const Bytes d = i < static_cast<long>(targets.size()) ? statistics_not_last(base_datagram) : mutate(base_datagram, m, rng);
        const auto& to = targets[i % targets.size()];
        if (sendto(fd, d.data(), d.size(), 0, reinterpret_cast<const sockaddr*>(&to), sizeof(to)) >= 0) {
            ++sent[m];
        }
        std::this_thread::sleep_until(start + std::chrono::duration_cast<std::chrono::steady_clock::duration>(period * (i + 1)));
    }
    close(fd);
    long total = 0;
    for (int m = 0; m < kMutations; ++m) {
        std::printf("%-20s %ld\n", kNames[m], sent[m]);
        total += sent[m];
    }
    const double secs = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    std::printf("sent %ld datagrams in %.1f s to %zu ports\n", total, secs, targets.size());
    return 0;
}
