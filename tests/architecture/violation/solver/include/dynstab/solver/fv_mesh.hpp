// Fixture: a solver header (empty).
