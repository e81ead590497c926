// The importers' SHA-256 of their sources (OpenSSL EVP): the FIPS 180-4 test vectors.
#include "import.hpp"

#include "quadface/error.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>

#include <unistd.h>

namespace fs = std::filesystem;

namespace {

std::string sha_of(const std::string& text) {
    const fs::path file =
        fs::temp_directory_path() / ("quadface_sha_" + std::to_string(::getpid()) + ".bin");
    std::ofstream(file, std::ios::binary) << text;
    const std::string digest = quadface::import::sha256_file(file);
    fs::remove(file);
    return digest;
}

} // namespace

TEST(Sha256, MatchesTheFips180Vectors) {
    EXPECT_EQ(sha_of(""), "e3b0c44298fc1c149afbf4c8996fb92427ae41e4649b934ca495991b7852b855");
    EXPECT_EQ(sha_of("abc"), "ba7816bf8f01cfea414140de5dae2223b00361a396177a9cb410ff61f20015ad");
    EXPECT_EQ(sha_of("abcdbcdecdefdefgefghfghighijhijkijkljklmklmnlmnomnopnopq"),
              "248d6a61d20638b8e5c026930c3e6039a33ce45964ff2167f6ecedd419db06c1");
    // Longer than the reader's 64 KiB buffer: the digest spans several updates.
    EXPECT_EQ(sha_of(std::string(1000000, 'a')),
              "cdc76e5c9914fb9281a1c7e284d73e67f1809a48a497200e046d39ccc7112cd0");
}

TEST(Sha256, AMissingFileIsInputErrorNamingIt) {
    try {
        (void)quadface::import::sha256_file("/nonexistent/quadface.bin");
        FAIL() << "no error";
    } catch (const quadface::Error& e) {
        EXPECT_EQ(e.kind(), quadface::ErrorKind::Input);
        EXPECT_NE(std::string(e.what()).find("/nonexistent/quadface.bin"), std::string::npos);
    }
}
