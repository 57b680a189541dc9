/**
 * Burst's Node-only helpers: reading and writing library files and folders, and the shipped
 * library from disk. (The page fetches libraries with fetchLibrary from index.ts.)
 */
export { loadShippedLibrary, readLibraryDir, readLibraryFile, writeLibraryFile, listLibraryFiles, shippedLibraryPath } from './core/motion/node-library.ts';
export * from './index.ts';
