export * from './runfile.ts';
