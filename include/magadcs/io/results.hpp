// Writing simulation results: CSV time histories and a JSON summary.
#pragma once

#include <chrono>
#include <iosfwd>
#include <string>
#include <vector>

#include "magadcs/sim/simulator.hpp"

namespace magadcs::io {

// history.csv: one row per output sample; the header names every column with its unit and
// frame. Every number is in its shortest round-trip form (it reads back as the same double).
void write_history_csv(std::ostream& out, const sim::Result& r);
// Its header line (with the estimator's columns where the run had one: Sample::estimate) and
// one row (with the line end), appended to out.
std::string history_csv_header(bool estimate = false);
void append_history_row(std::string& out, const sim::Sample& s);
// The row's numbers in the header's order and units (the Python module's history): out holds
// history_columns(s.estimate.has_value()) values.
std::size_t history_columns(bool estimate);
void history_values(const sim::Sample& s, double* out);
// The summary and the scenario's name as JSON.
std::string summary_json(const sim::Scenario& sc, const sim::Result& r, const std::string& controller);

// Throws Error unless dir can be the results folder: not an existing file, and its nearest
// existing ancestor a folder. For the command line, before the run (write_results checks too).
void check_results_folder(const std::string& dir);

// A run's results folder, written as the run goes: the rows stream to DIR/history.csv.partial
// (whole rows, in blocks of 64 KiB and at least once a second, so that a run killed on the way
// leaves a parseable file of the rows so far), and finish() writes summary.json and moves the
// history to DIR/history.csv. Until finish(), results of an earlier run in DIR stay untouched;
// a writer destroyed unfinished (a run that failed) removes its partial file.
class ResultsWriter final : public sim::SampleSink {
 public:
  // Throws Error, before writing anything, for a scenario name that check_scenario_name
  // refuses or a dir that check_results_folder refuses; creates dir.
  ResultsWriter(const std::string& dir, const sim::Scenario& sc);
  ~ResultsWriter() override;
  ResultsWriter(const ResultsWriter&) = delete;
  ResultsWriter& operator=(const ResultsWriter&) = delete;

  void add(const sim::Sample& s) override;
  // The summary of r (its history is not read: the rows came through add()).
  void finish(const sim::Scenario& sc, const sim::Result& r, const std::string& controller);
  [[nodiscard]] long rows() const { return rows_; }

 private:
  void write_block();
  void remove_created() noexcept;
  std::string dir_, partial_, buf_;
  std::vector<std::string> created_;  // the folders the constructor created, deepest first
  int fd_ = -1;
  long rows_ = 0;
  bool finished_ = false;
  std::chrono::steady_clock::time_point last_write_;
};

// Writes r's history.csv and summary.json into dir (created if needed) through a ResultsWriter:
// a failed write leaves no half result. Throws Error, before writing anything, for a scenario
// name that check_scenario_name refuses.
void write_results(const std::string& dir, const sim::Scenario& sc, const sim::Result& r,
                   const std::string& controller);

}  // namespace magadcs::io
