// Beside planted.cpp: allowed.
#pragma once
#include <cstdint>
