// placeholder so tentacle_io has a source until scenario parsing lands
namespace tentacle { int tentacle_io_placeholder() { return 0; } }
