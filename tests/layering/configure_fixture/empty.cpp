// Compiled by nothing: the fixture project is only configured.
