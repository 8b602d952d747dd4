/** The app's name and version: part of what a fitness is a function of (recorded in run files). */
import pkg from '../../package.json' with { type: 'json' };

export const APP_NAME: string = pkg.name;
export const APP_VERSION: string = pkg.version;
