#pragma once
// Rows of one query over a campaign store (DIR/campaign.sqlite), read directly with SQLite
// while the test looks at what the coordinator made durable. Test code only.

#include <sqlite3.h>

#include <cstdint>
#include <filesystem>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <vector>

namespace tcopt::test_support {

/// Every row of `sql` over `store`'s campaign.sqlite, each column read as `Cell`
/// (std::string: its text, "" for NULL; std::int64_t: its integer). Throws
/// std::runtime_error when the store cannot be opened or the query not prepared.
template <typename Cell>
std::vector<std::vector<Cell>> store_rows(const std::filesystem::path& store, const char* sql) {
  static_assert(std::is_same_v<Cell, std::string> || std::is_same_v<Cell, std::int64_t>);
  sqlite3* db = nullptr;
  const std::string path = (store / "campaign.sqlite").string();
  if (sqlite3_open_v2(path.c_str(), &db, SQLITE_OPEN_READONLY, nullptr) != SQLITE_OK) {
    sqlite3_close(db);
    throw std::runtime_error("cannot open " + path);
  }
  sqlite3_stmt* q = nullptr;
  if (sqlite3_prepare_v2(db, sql, -1, &q, nullptr) != SQLITE_OK) {
    const std::string why = sqlite3_errmsg(db);
    sqlite3_close(db);
    throw std::runtime_error(std::string(sql) + ": " + why);
  }
  std::vector<std::vector<Cell>> rows;
  while (sqlite3_step(q) == SQLITE_ROW) {
    std::vector<Cell> row;
    for (int i = 0; i < sqlite3_column_count(q); ++i) {
      if constexpr (std::is_same_v<Cell, std::string>) {
        const unsigned char* t = sqlite3_column_text(q, i);
        row.emplace_back(t ? reinterpret_cast<const char*>(t) : "");
      } else {
        row.push_back(sqlite3_column_int64(q, i));
      }
    }
    rows.push_back(std::move(row));
  }
  sqlite3_finalize(q);
  sqlite3_close(db);
  return rows;
}

}  // namespace tcopt::test_support
