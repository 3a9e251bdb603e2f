//! OMPL benchmark log writer (skeleton; being moved here from xtask).
