// PLACEHOLDER (render helper replaces).
namespace cobuild::render {}
