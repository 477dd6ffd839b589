/** The path of the extension the package carries (lib/motion.so). */
export function getLoadablePath(): string;
/** Loads the extension into a better-sqlite3 Database (anything with loadExtension(path)). */
export function load(db: { loadExtension(path: string): unknown }): void;
