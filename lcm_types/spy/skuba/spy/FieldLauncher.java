// Starts lcm-spy and opens the "Skuba field" view of the given channels as soon as each one
// appears, through lcm-spy's own channel menu (tools/lcm-spy.sh --field CHANNEL).
//
//   java -cp lcm.jar:jchart2d.jar:skuba_lcm_types.jar skuba.spy.FieldLauncher \
//        [--field CHANNEL]... [--lcm-url=URL]
package skuba.spy;

import java.awt.Component;
import java.awt.Container;
import java.awt.Frame;
import java.awt.Point;
import java.awt.Rectangle;
import java.awt.Window;
import java.awt.event.InputEvent;
import java.awt.event.MouseEvent;
import java.util.ArrayList;
import java.util.List;
import javax.swing.JMenuItem;
import javax.swing.JTable;
import javax.swing.SwingUtilities;

import lcm.spy.Spy;

public final class FieldLauncher {
    private FieldLauncher() {}

    public static void main(String[] args) throws Exception {
        List<String> channels = new ArrayList<>();
        String url = null;
        for (int i = 0; i < args.length; ++i) {
            String a = args[i];
            if (a.equals("--field") && i + 1 < args.length) {
                channels.add(args[++i]);
            } else if (a.startsWith("--lcm-url=")) {
                url = a.substring("--lcm-url=".length());
            } else if ((a.equals("--lcm-url") || a.equals("-l")) && i + 1 < args.length) {
                url = args[++i];
            } else {
                System.err.println("FieldLauncher: unknown argument '" + a + "'");
                System.exit(2);
            }
        }
        final Spy spy = new Spy(url);
        int opened = 0;
        long deadline = System.currentTimeMillis() + 60_000;
        List<String> todo = new ArrayList<>(channels);
        while (!todo.isEmpty() && System.currentTimeMillis() < deadline) {
            Thread.sleep(200);
            for (String ch : new ArrayList<>(todo)) {
                if (open(spy, ch, opened)) {
                    todo.remove(ch);
                    System.out.println("FieldLauncher: opened the field view of " + ch);
                    ++opened;
                }
            }
        }
        for (String ch : todo) {
            System.out.println("FieldLauncher: channel " + ch + " never appeared");
        }
    }

    /** Right-clicks the channel's row in lcm-spy's table and chooses the plugin's menu entry. */
    private static boolean open(final Spy spy, final String channel, final int index) throws Exception {
        final boolean[] done = {false};
        SwingUtilities.invokeAndWait(() -> {
            JTable table = null;
            for (Frame f : Frame.getFrames()) {
                if ("LCM Spy".equals(f.getTitle())) {
                    table = find(f, JTable.class);
                }
            }
            if (table == null) {
                return;
            }
            for (int row = 0; row < table.getRowCount(); ++row) {
                String name;
                try {
                    name = String.valueOf(table.getValueAt(row, 0));
                } catch (IndexOutOfBoundsException racing) {
                    // lcm-spy adds rows from its LCM thread, and its sorter's index can lag
                    // the model's rows for a moment: look again at the next poll.
                    return;
                }
                if (!channel.equals(name)) {
                    continue;
                }
                Rectangle r = table.getCellRect(row, 0, true);
                Point p = new Point(r.x + r.width / 2, r.y + r.height / 2);
                MouseEvent e = new MouseEvent(table, MouseEvent.MOUSE_PRESSED, System.currentTimeMillis(),
                                              InputEvent.BUTTON3_DOWN_MASK, p.x, p.y, 1, true, MouseEvent.BUTTON3);
                spy.showPopupMenu(e);
                JMenuItem item = null;
                for (Window w : Window.getWindows()) {
                    JMenuItem it = findItem(w, FieldPlugin.ACTION_NAME);
                    if (it != null && it.isShowing()) {
                        item = it;
                    }
                }
                if (item == null) {
                    return;
                }
                item.doClick();
                javax.swing.MenuSelectionManager.defaultManager().clearSelectedPath();
                javax.swing.JPopupMenu menu = (javax.swing.JPopupMenu) SwingUtilities.getAncestorOfClass(
                    javax.swing.JPopupMenu.class, item);
                if (menu != null) {
                    menu.setVisible(false);
                }
                // The view's window is titled by the channel: place the views side by side.
                for (Frame f : Frame.getFrames()) {
                    if (channel.equals(f.getTitle())) {
                        f.setBounds(420 + 570 * (index % 2), 410 * (index / 2), 560, 400);
                    }
                }
                done[0] = true;
                return;
            }
        });
        return done[0];
    }

    private static <T> T find(Container c, Class<T> cls) {
        for (Component k : c.getComponents()) {
            if (cls.isInstance(k)) {
                return cls.cast(k);
            }
            if (k instanceof Container) {
                T t = find((Container) k, cls);
                if (t != null) {
                    return t;
                }
            }
        }
        return null;
    }

    private static JMenuItem findItem(Container c, String text) {
        for (Component k : c.getComponents()) {
            if (k instanceof JMenuItem && text.equals(((JMenuItem) k).getText())) {
                return (JMenuItem) k;
            }
            if (k instanceof Container) {
                JMenuItem t = findItem((Container) k, text);
                if (t != null) {
                    return t;
                }
            }
        }
        return null;
    }
}
