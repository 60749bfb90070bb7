// The deck tests' check of a refusal: the text of the DeckError a call throws.
#pragma once

#include <functional>
#include <string>

#include <catch2/catch.hpp>

#include "io/deck/deck_reader.hpp"

namespace geospar::test {

// The message of the DeckError that `f` throws; fails the test when it throws none.
inline std::string message_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const io::DeckError& e) {
    return e.what();
  }
  FAIL("no DeckError was thrown");
  return {};
}

}  // namespace geospar::test
