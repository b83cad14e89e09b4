#include "connection.hpp"

#include <fstream>
#include <sstream>

#include "fourpop/api/bearer_token.hpp"

namespace fourpop::client {
namespace {

std::string trim(const std::string& text) {
  const auto first = text.find_first_not_of(" \t\r\n");
  if (first == std::string::npos) return {};
  const auto last = text.find_last_not_of(" \t\r\n");
  return text.substr(first, last - first + 1);
}

}  // namespace

std::string read_file_or_throw(const std::string& path, const std::string& what) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw CommandError(ExitCode::usage, "cannot read " + what + " '" + path + "'");
  std::ostringstream content;
  content << in.rdbuf();
  return content.str();
}

std::string resolve_token(const ConnectionOptions& options) {
  std::string token, source;
  if (!options.token.empty()) {
    token = options.token;
    source = "--token (or $FOURPOP_TOKEN)";
  } else if (!options.token_file.empty()) {
    const std::string content = read_file_or_throw(options.token_file, "token file");
    token = trim(content.substr(0, content.find('\n')));
    source = "--token-file '" + options.token_file + "'";
  }
  // Before the token reaches ClientContext::AddMetadata, which aborts on a byte gRPC cannot
  // carry and prints the token doing so. The message names the problem, never the token.
  if (const auto problem = api::bearer_token_problem(token))
    throw CommandError(ExitCode::usage, source + ": " + *problem);
  return token;
}

Connection::Connection(ConnectionOptions options)
    : options_(std::move(options)), token_(resolve_token(options_)) {
  std::shared_ptr<grpc::ChannelCredentials> credentials;
  if (!options_.tls && !options_.ca_cert.empty())
    throw CommandError(ExitCode::usage,
                       "--ca-cert needs --tls: the CA file is used only for a TLS connection");
  if (options_.tls) {
    grpc::SslCredentialsOptions ssl;
    if (!options_.ca_cert.empty()) {
      ssl.pem_root_certs = read_file_or_throw(options_.ca_cert, "CA certificate");
      // gRPC reports a file without a certificate only at the first call, as "empty address
      // list", which reads like a network fault.
      if (ssl.pem_root_certs.find("-----BEGIN CERTIFICATE-----") == std::string::npos)
        throw CommandError(ExitCode::usage, "--ca-cert: '" + options_.ca_cert +
                                                "' holds no PEM certificate (-----BEGIN "
                                                "CERTIFICATE-----)");
    }
    credentials = grpc::SslCredentials(ssl);
  } else {
    credentials = grpc::InsecureChannelCredentials();
  }
  channel_ = grpc::CreateChannel(options_.server, credentials);
  stub_ = v1::CollisionService::NewStub(channel_);
}

std::unique_ptr<grpc::ClientContext> Connection::context(bool with_deadline) const {
  auto context = std::make_unique<grpc::ClientContext>();
  // Over a plain channel call credentials are refused, so the token travels as ordinary
  // metadata (docs/toolchain.md, gRPC behaviour); the daemon checks it in its handlers.
  if (!token_.empty()) context->AddMetadata("authorization", "Bearer " + token_);
  if (with_deadline) {
    const auto timeout = std::chrono::duration_cast<std::chrono::milliseconds>(
        std::chrono::duration<double>(options_.timeout_s));
    context->set_deadline(std::chrono::system_clock::now() + timeout);
  }
  return context;
}

std::string describe_status(const grpc::Status& status, const std::string& server,
                            const std::string& action, double timeout_s) {
  std::ostringstream message;
  switch (status.error_code()) {
    case grpc::StatusCode::UNAVAILABLE: {
      const std::string& why = status.error_message();
      message << "cannot reach fourpopd at " << server << ": " << why;
      // The two TLS mismatches gRPC reports in its own words.
      if (why.find("certificate verify failed") != std::string::npos)
        message << " (the daemon's certificate is not signed by a CA this client trusts: pass "
                   "its CA with --ca-cert FILE)";
      else if (why.find("Socket closed") != std::string::npos)
        message << " (if fourpopd serves TLS, connect with --tls --ca-cert FILE)";
      break;
    }
    case grpc::StatusCode::DEADLINE_EXCEEDED:
      message << "cannot reach fourpopd at " << server << ": no answer to " << action << " within "
              << timeout_s << " s (raise --timeout for a slow server)";
      break;
    case grpc::StatusCode::UNAUTHENTICATED:
    case grpc::StatusCode::PERMISSION_DENIED:
      message << "fourpopd at " << server << " refused " << action << ": " << status.error_message()
              << " (pass a token with --token, --token-file or $FOURPOP_TOKEN)";
      break;
    case grpc::StatusCode::INVALID_ARGUMENT:
      message << "invalid request: " << status.error_message();
      break;
    case grpc::StatusCode::NOT_FOUND:
      message << status.error_message();
      break;
    default:
      message << action << " failed: " << status.error_message();
  }
  return message.str();
}

void Connection::check(const grpc::Status& status, const std::string& action) const {
  if (status.ok()) return;
  throw CommandError(exit_code_for(status.error_code()),
                     describe_status(status, options_.server, action, options_.timeout_s));
}

}  // namespace fourpop::client
