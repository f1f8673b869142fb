// The bands' colours. The define is the graph's (`warm`): a module tests it as the shader would.
#ifdef WARM
const LEFT = vec4f(1.0, 0.5, 0.0, 1.0);
const RIGHT = vec4f(1.0, 0.0, 0.0, 1.0);
#else
const LEFT = vec4f(0.0, 0.0, 1.0, 1.0);
const RIGHT = vec4f(0.0, 1.0, 0.0, 1.0);
#endif
