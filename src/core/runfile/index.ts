export * from './runfile.ts';
export * from './lifecycle.ts';
