#pragma once

#include <filesystem>
#include <set>
#include <string>

namespace tcopt::transport {

/// A CURVE key pair as Z85 text (40 characters each).
struct CurveKeyPair {
  std::string public_key;
  std::string secret_key;
};

/// A fresh key pair from libzmq (libsodium underneath).
CurveKeyPair generate_curve_keys();

/// The coordinator's side: its own secret key and the public keys it accepts, by role: a
/// client key opens the client API only, a worker key the worker socket only.
struct ServerKeys {
  bool enabled = false;                   ///< false: plain (loopback or --insecure)
  CurveKeyPair server;                    ///< the coordinator's own pair
  std::set<std::string> allowed_clients;  ///< public keys of clients (API socket)
  std::set<std::string> allowed_workers;  ///< public keys of workers (worker socket)
};

/// A worker's or a client's side: its own pair and the coordinator's public key.
struct ClientKeys {
  bool enabled = false;
  CurveKeyPair client;
  std::string server_public_key;
};

/// Key directory layout written by `tcopt keys --out DIR` (Z85 text, one key per file):
///   server.public, server.secret        the coordinator's pair
///   client.public, client.secret        a pair for clients (submit, status, results)
///   worker.public, worker.secret        a pair for workers
///   allowed_clients, allowed_workers    public keys the coordinator accepts on its client
///                                       and its worker socket, one per line
/// The coordinator reads server.* and allowed_*; clients read server.public and client.*,
/// workers server.public and worker.*. Throws InputError naming the file for a missing or
/// bad key.
void write_key_directory(const std::filesystem::path& directory);
/// A client's key directory (server.public, client.public, client.secret; the directory and
/// the secret readable by their owner only) for `client`, a pair the coordinator with
/// `server_public` accepts: what a coordinator's own hosted optimisations connect with.
void write_client_key_directory(const std::filesystem::path& directory,
                                const std::string& server_public, const CurveKeyPair& client);
ServerKeys load_server_keys(const std::filesystem::path& directory);
ClientKeys load_client_keys(const std::filesystem::path& directory);
ClientKeys load_worker_keys(const std::filesystem::path& directory);

/// True for endpoints only this machine can reach: ipc://, inproc://, and tcp:// on
/// 127.0.0.0/8, ::1 or localhost. Anything else needs CURVE keys or an explicit --insecure.
bool is_local_endpoint(const std::string& endpoint);

}  // namespace tcopt::transport
