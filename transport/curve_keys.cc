#include "transport/curve_keys.h"

#include <arpa/inet.h>
#include <sys/stat.h>
#include <zmq.h>

#include <fstream>
#include <sstream>
#include <stdexcept>

#include "common/util/input_error.h"

namespace tcopt::transport {
namespace {

bool is_z85_key(const std::string& key) {
  if (key.size() != 40) return false;
  unsigned char decoded[32];
  return zmq_z85_decode(decoded, key.c_str()) != nullptr;
}

std::string read_key(const std::filesystem::path& file) {
  std::ifstream in(file);
  if (!in) throw InputError(file.string(), "cannot open key file");
  std::string key;
  in >> key;
  if (!is_z85_key(key))
    throw InputError(file.string(), "does not hold a 40-character Z85 CURVE key");
  return key;
}

void write_file(const std::filesystem::path& file, const std::string& text, bool secret) {
  std::ofstream out(file);
  if (!out) throw std::runtime_error("cannot write " + file.string());
  out << text << '\n';
  out.close();
  if (secret) chmod(file.c_str(), 0600);
}

}  // namespace

CurveKeyPair generate_curve_keys() {
  char public_key[41] = {};
  char secret_key[41] = {};
  if (zmq_curve_keypair(public_key, secret_key) != 0) {
    throw std::runtime_error("libzmq was built without CURVE support");
  }
  return {public_key, secret_key};
}

void write_key_directory(const std::filesystem::path& directory) {
  std::filesystem::create_directories(directory);
  const auto server = generate_curve_keys();
  const auto client = generate_curve_keys();
  const auto worker = generate_curve_keys();
  write_file(directory / "server.public", server.public_key, false);
  write_file(directory / "server.secret", server.secret_key, true);
  write_file(directory / "client.public", client.public_key, false);
  write_file(directory / "client.secret", client.secret_key, true);
  write_file(directory / "worker.public", worker.public_key, false);
  write_file(directory / "worker.secret", worker.secret_key, true);
  write_file(directory / "allowed_clients", client.public_key, false);
  write_file(directory / "allowed_workers", worker.public_key, false);
}

void write_client_key_directory(const std::filesystem::path& directory,
                                const std::string& server_public, const CurveKeyPair& client) {
  std::filesystem::create_directories(directory);
  chmod(directory.c_str(), 0700);
  write_file(directory / "server.public", server_public, false);
  write_file(directory / "client.public", client.public_key, false);
  write_file(directory / "client.secret", client.secret_key, true);
}

namespace {

std::set<std::string> read_allowed_keys(const std::filesystem::path& allowed) {
  std::ifstream in(allowed);
  if (!in) {
    throw InputError(allowed.string(),
                     "cannot open the list of allowed keys (tcopt keys writes allowed_clients "
                     "and allowed_workers)");
  }
  std::set<std::string> keys;
  std::string key;
  int line = 0;
  while (in >> key) {
    ++line;
    if (!is_z85_key(key)) {
      throw InputError(allowed.string() + ":" + std::to_string(line),
                       "is not a 40-character Z85 CURVE public key");
    }
    keys.insert(key);
  }
  if (keys.empty()) throw InputError(allowed.string(), "lists no key");
  return keys;
}

ClientKeys load_role_keys(const std::filesystem::path& directory, const std::string& role) {
  ClientKeys keys;
  keys.enabled = true;
  keys.client = {read_key(directory / (role + ".public")),
                 read_key(directory / (role + ".secret"))};
  keys.server_public_key = read_key(directory / "server.public");
  return keys;
}

}  // namespace

ServerKeys load_server_keys(const std::filesystem::path& directory) {
  ServerKeys keys;
  keys.enabled = true;
  keys.server = {read_key(directory / "server.public"), read_key(directory / "server.secret")};
  keys.allowed_clients = read_allowed_keys(directory / "allowed_clients");
  keys.allowed_workers = read_allowed_keys(directory / "allowed_workers");
  for (const auto& key : keys.allowed_clients) {
    if (keys.allowed_workers.contains(key)) {
      throw InputError((directory / "allowed_workers").string(),
                       "key " + key + " is also in allowed_clients: a key has one role");
    }
  }
  return keys;
}

ClientKeys load_client_keys(const std::filesystem::path& directory) {
  return load_role_keys(directory, "client");
}

ClientKeys load_worker_keys(const std::filesystem::path& directory) {
  return load_role_keys(directory, "worker");
}

bool is_local_endpoint(const std::string& endpoint) {
  if (endpoint.starts_with("ipc://") || endpoint.starts_with("inproc://")) return true;
  if (!endpoint.starts_with("tcp://")) return false;
  std::string host = endpoint.substr(6);
  const auto colon = host.rfind(':');
  if (colon == std::string::npos) return false;
  host = host.substr(0, colon);
  if (host.starts_with("[") && host.ends_with("]")) host = host.substr(1, host.size() - 2);
  if (host == "localhost" || host == "::1") return true;
  // 127.0.0.0/8 as a numeric address only: a host name such as "127.example.net" resolves
  // anywhere.
  in_addr address{};
  return inet_pton(AF_INET, host.c_str(), &address) == 1 && (ntohl(address.s_addr) >> 24) == 127;
}

}  // namespace tcopt::transport
