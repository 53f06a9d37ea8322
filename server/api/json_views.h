// JSON representations of stored records as the API returns them (schema/openapi.yaml, components).
// Thread-safety: pure functions.
#pragma once
#include <nlohmann/json.hpp>

#include "server/store/records.h"

namespace st::server::api {

nlohmann::json ToJson(const store::Room& room);
nlohmann::json ToJson(const store::Port& port);
nlohmann::json ToJson(const store::Instrument& instrument);
nlohmann::json ToJson(const store::ProcedureType& type);
nlohmann::json ToJson(const store::Trainee& trainee);
nlohmann::json ToJson(const store::Session& session);
nlohmann::json ToJson(const store::Event& event);
nlohmann::json ToJson(const store::Alert& alert);
nlohmann::json ToJson(const store::TokenRecord& token);  // never includes the hash
nlohmann::json ToJson(const store::AuditEntry& entry);
nlohmann::json ToJson(const store::Job& job);
// A stored JSON text as a value ({} when empty or broken, which the store never writes).
nlohmann::json ParseStored(const std::string& text);

}  // namespace st::server::api
