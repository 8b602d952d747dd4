// comlink ships this module's types as node-adapter.d.ts next to node-adapter.mjs, which
// TypeScript does not pair with an .mjs import; the runtime path needs the extension.
declare module 'comlink/dist/esm/node-adapter.mjs' {
  import nodeEndpoint from 'comlink/dist/esm/node-adapter';
  export default nodeEndpoint;
}
