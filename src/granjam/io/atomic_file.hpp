// Atomic file writes: placeholder, being written.
#pragma once
