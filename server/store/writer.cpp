#include "server/store/writer.h"

#include <vector>

namespace st::server::store {

Writer::Writer(std::unique_ptr<Db> db, std::size_t max_group) : db_(std::move(db)), max_group_(max_group) {
  thread_ = std::thread([this] { loop(); });
}

Writer::~Writer() {
  {
    std::lock_guard lock(mutex_);
    stopping_ = true;
  }
  wake_.notify_all();
  thread_.join();
}

void Writer::submit(Op op) {
  {
    std::lock_guard lock(mutex_);
    if (stopping_) {
      op.done(std::make_exception_ptr(StoreError("store is shutting down", SQLITE_MISUSE)));
      return;
    }
    queue_.push_back(std::move(op));
  }
  wake_.notify_one();
}

std::size_t Writer::queued() const {
  std::lock_guard lock(mutex_);
  return queue_.size();
}

std::uint64_t Writer::commits() const {
  std::lock_guard lock(mutex_);
  return commits_;
}

void Writer::loop() {
  std::vector<Op> group;
  std::vector<std::exception_ptr> errors;
  for (;;) {
    {
      std::unique_lock lock(mutex_);
      wake_.wait(lock, [this] { return stopping_ || !queue_.empty(); });
      if (queue_.empty()) return;  // stopping and drained
      while (!queue_.empty() && group.size() < max_group_) {
        group.push_back(std::move(queue_.front()));
        queue_.pop_front();
      }
    }
    errors.assign(group.size(), nullptr);
    std::exception_ptr commit_error;
    try {
      db_->exec("BEGIN IMMEDIATE");
      for (std::size_t i = 0; i < group.size(); ++i) {
        db_->exec("SAVEPOINT op");
        try {
          group[i].apply(*db_);
          db_->exec("RELEASE op");
        } catch (...) {
          errors[i] = std::current_exception();
          // A full disk or an I/O error can make SQLite roll the whole transaction back by itself: then
          // nothing of the group stands, and every op must hear this op's error, not "no such savepoint".
          if (sqlite3_get_autocommit(db_->handle())) throw;
          db_->exec("ROLLBACK TO op");
          db_->exec("RELEASE op");
        }
      }
      db_->exec("COMMIT");
    } catch (...) {
      commit_error = std::current_exception();
      try {
        db_->exec("ROLLBACK");
      } catch (...) {  // no transaction left to roll back
      }
    }
    {
      std::lock_guard lock(mutex_);
      ++commits_;
    }
    for (std::size_t i = 0; i < group.size(); ++i) group[i].done(commit_error ? commit_error : errors[i]);
    group.clear();
  }
}

}  // namespace st::server::store
