// Loads every phri LCM type class from the types jar and decodes every event of an LCM log
// with the class whose fingerprint its bytes start with, as lcm-spy does.
// Usage: java -cp CLASSPATH LcmTypesCheck.java JAR LOG
// Prints "class NAME" per type, "channel NAME TYPE COUNT" per channel and "ARM_STATUS q ..."
// for the first ARM_STATUS; exits 1 when a class does not load or an event does not decode.
import java.io.EOFException;
import java.lang.reflect.Field;
import java.nio.ByteBuffer;
import java.util.*;
import java.util.jar.JarFile;

public class LcmTypesCheck {
  public static void main(String[] args) throws Exception {
    Map<Long, Class<?>> byFingerprint = new HashMap<>();
    int failures = 0;
    try (JarFile jar = new JarFile(args[0])) {
      for (String entry : Collections.list(jar.entries()).stream().map(e -> e.getName()).sorted().toList()) {
        if (!entry.startsWith("phri/") || !entry.endsWith(".class")) continue;
        String name = entry.substring(0, entry.length() - 6).replace('/', '.');
        try {
          Class<?> c = Class.forName(name);
          if (!lcm.lcm.LCMEncodable.class.isAssignableFrom(c)) throw new Exception("not an LCMEncodable");
          byFingerprint.put(c.getField("LCM_FINGERPRINT").getLong(null), c);
          System.out.println("class " + name);
        } catch (Throwable t) {
          System.out.println("FAIL: class " + name + ": " + t);
          ++failures;
        }
      }
    }
    // What lcm-spy's plots need (the NoClassDefFoundError of a class path without jchart2d).
    Class.forName("info.monitorenter.gui.chart.ITrace2D");
    Class.forName("lcm.spy.Spy", false, LcmTypesCheck.class.getClassLoader());

    Map<String, Integer> counts = new TreeMap<>();
    Map<String, String> types = new TreeMap<>();
    boolean printed = false;
    lcm.logging.Log log = new lcm.logging.Log(args[1], "r");
    while (true) {
      lcm.logging.Log.Event event;
      try {
        event = log.readNext();
      } catch (EOFException end) {
        break;
      }
      if (event.channel.startsWith("LCM_")) continue;  // LCM's own (LCM_SELF_TEST), not phri's
      Class<?> c = event.data.length >= 8 ? byFingerprint.get(ByteBuffer.wrap(event.data, 0, 8).getLong()) : null;
      if (c == null) {
        System.out.println("FAIL: " + event.channel + ": no phri type has the fingerprint of its message");
        ++failures;
        continue;
      }
      Object message;
      try {
        message = c.getConstructor(byte[].class).newInstance((Object) event.data);
      } catch (Throwable t) {
        System.out.println("FAIL: " + event.channel + ": " + c.getName() + " does not decode it: " + t.getCause());
        ++failures;
        continue;
      }
      counts.merge(event.channel, 1, Integer::sum);
      types.put(event.channel, c.getName());
      if (event.channel.equals("ARM_STATUS") && !printed) {
        Field q = c.getField("q");
        System.out.println("ARM_STATUS q " + Arrays.toString((double[]) q.get(message)).replaceAll("[\\[\\] ]", ""));
        printed = true;
      }
    }
    log.close();
    for (String channel : counts.keySet()) System.out.println("channel " + channel + " " + types.get(channel) + " " + counts.get(channel));
    System.exit(failures == 0 ? 0 : 1);
  }
}
