// lcm-spy plugin: the field with what a vision_detection_t, ground_truth_t or ai_debug_t
// message shows (docs/viewer.md). lcm-spy finds it on its classpath (tools/lcm-spy.sh puts
// the project's jar there) and offers "Skuba field" in a channel's right-click menu.
package skuba.spy;

import java.awt.BasicStroke;
import java.awt.Color;
import java.awt.Dimension;
import java.awt.Font;
import java.awt.Graphics;
import java.awt.Graphics2D;
import java.awt.RenderingHints;
import java.awt.Window;
import java.awt.event.ActionEvent;
import java.awt.geom.Ellipse2D;
import java.awt.geom.Path2D;
import javax.swing.AbstractAction;
import javax.swing.Action;
import javax.swing.JDesktopPane;
import javax.swing.JInternalFrame;
import javax.swing.JPanel;
import javax.swing.SwingUtilities;
import javax.swing.Timer;

import lcm.spy.ChannelData;
import lcm.spy.SpyPlugin;

public class FieldPlugin implements SpyPlugin {
    public static final String ACTION_NAME = "Skuba field";

    @Override
    public boolean canHandle(long fingerprint) {
        return fingerprint == skuba.vision_detection_t.LCM_FINGERPRINT
            || fingerprint == skuba.ground_truth_t.LCM_FINGERPRINT
            || fingerprint == skuba.ai_debug_t.LCM_FINGERPRINT;
    }

    @Override
    public Action getAction(final JDesktopPane desktop, final ChannelData cd) {
        return new AbstractAction(ACTION_NAME) {
            @Override
            public void actionPerformed(ActionEvent e) {
                FieldPanel panel = new FieldPanel(cd);
                JInternalFrame frame = new JInternalFrame(cd.name + " (field)", true, false, true, true);
                frame.setContentPane(panel);
                frame.setSize(720, 500);
                frame.setVisible(true);
                desktop.add(frame);
                Window w = SwingUtilities.getWindowAncestor(desktop);
                if (w != null) {
                    w.setSize(760, 560);
                }
                try {
                    frame.setMaximum(true);
                } catch (java.beans.PropertyVetoException ignored) {
                    // stays at its size
                }
            }
        };
    }

    /** Draws cd.last (the channel's latest decoded message) 20 times a second. */
    static final class FieldPanel extends JPanel {
        // common/field_geometry.hpp defaults (SSL Division B), metres
        static final double LENGTH = 9.0, WIDTH = 6.0, BOUNDARY = 0.3, GOAL_WIDTH = 1.0, GOAL_DEPTH = 0.18;
        static final double DEFENSE_DEPTH = 1.0, DEFENSE_WIDTH = 2.0, CIRCLE = 0.5, ROBOT_R = 0.09, BALL_R = 0.0215;
        static final Color BLUE = new Color(0x1f, 0x5e, 0xff), YELLOW = new Color(0xff, 0xd0, 0x00);
        static final Color BALL = new Color(0xff, 0x7a, 0x00), GRASS = new Color(0x1d, 0x6b, 0x33);

        private final ChannelData cd;
        private double scale, ox, oy;
        long drawn = 0;

        FieldPanel(ChannelData cd) {
            this.cd = cd;
            setPreferredSize(new Dimension(720, 480));
            setBackground(new Color(0x10, 0x14, 0x18));
            new Timer(50, ev -> repaint()).start();
        }

        private double px(double x) { return ox + x * scale; }
        private double py(double y) { return oy - y * scale; }

        @Override
        protected void paintComponent(Graphics g0) {
            super.paintComponent(g0);
            Graphics2D g = (Graphics2D) g0;
            g.setRenderingHint(RenderingHints.KEY_ANTIALIASING, RenderingHints.VALUE_ANTIALIAS_ON);
            double fw = LENGTH + 2 * BOUNDARY + 0.3, fh = WIDTH + 2 * BOUNDARY + 0.3 + 0.6; // room for a title
            scale = Math.min(getWidth() / fw, getHeight() / fh);
            ox = getWidth() / 2.0;
            oy = getHeight() / 2.0 + 0.3 * scale;
            drawField(g);
            Object m = cd.last;
            String title = cd.name + ": no message yet";
            if (m instanceof skuba.ground_truth_t) {
                title = drawTruth(g, (skuba.ground_truth_t) m);
            } else if (m instanceof skuba.vision_detection_t) {
                title = drawVision(g, (skuba.vision_detection_t) m);
            } else if (m instanceof skuba.ai_debug_t) {
                title = drawAi(g, (skuba.ai_debug_t) m);
            }
            g.setColor(Color.WHITE);
            g.setFont(new Font(Font.SANS_SERIF, Font.BOLD, 13));
            g.drawString(title, 8, 16);
            ++drawn;
        }

        private void drawField(Graphics2D g) {
            double hl = LENGTH / 2, hw = WIDTH / 2;
            g.setColor(new Color(0x15, 0x51, 0x2a));
            g.fill(rect(-hl - BOUNDARY, hw + BOUNDARY, hl + BOUNDARY, -hw - BOUNDARY));
            g.setColor(GRASS);
            g.fill(rect(-hl, hw, hl, -hw));
            g.setColor(Color.WHITE);
            g.setStroke(new BasicStroke(1.2f));
            g.draw(rect(-hl, hw, hl, -hw));
            line(g, 0, hw, 0, -hw);
            g.draw(new Ellipse2D.Double(px(-CIRCLE), py(CIRCLE), 2 * CIRCLE * scale, 2 * CIRCLE * scale));
            for (int s = -1; s <= 1; s += 2) {
                double gx = s * hl, d = DEFENSE_DEPTH, w = DEFENSE_WIDTH / 2;
                line(g, gx, w, gx - s * d, w);
                line(g, gx - s * d, w, gx - s * d, -w);
                line(g, gx - s * d, -w, gx, -w);
                g.setStroke(new BasicStroke(2.5f));
                double gw = GOAL_WIDTH / 2;
                line(g, gx, gw, gx + s * GOAL_DEPTH, gw);
                line(g, gx + s * GOAL_DEPTH, gw, gx + s * GOAL_DEPTH, -gw);
                line(g, gx + s * GOAL_DEPTH, -gw, gx, -gw);
                g.setStroke(new BasicStroke(1.2f));
            }
        }

        private java.awt.geom.Rectangle2D rect(double x0, double y0, double x1, double y1) {
            return new java.awt.geom.Rectangle2D.Double(px(x0), py(y0), (x1 - x0) * scale, (y0 - y1) * scale);
        }

        private void line(Graphics2D g, double x0, double y0, double x1, double y1) {
            g.draw(new java.awt.geom.Line2D.Double(px(x0), py(y0), px(x1), py(y1)));
        }

        private void robot(Graphics2D g, double x, double y, double theta, int id, Color c, String label) {
            double r = Math.max(4, ROBOT_R * scale);
            g.setColor(c);
            g.fill(new Ellipse2D.Double(px(x) - r, py(y) - r, 2 * r, 2 * r));
            g.setColor(Color.BLACK);
            g.setStroke(new BasicStroke(2f));
            g.draw(new java.awt.geom.Line2D.Double(px(x) + 0.45 * r * Math.cos(theta), py(y) - 0.45 * r * Math.sin(theta),
                                                   px(x) + r * Math.cos(theta), py(y) - r * Math.sin(theta)));
            g.setColor(Color.WHITE);
            g.setFont(new Font(Font.SANS_SERIF, Font.BOLD, 11));
            g.drawString(Integer.toString(id), (float) (px(x) + r), (float) (py(y) - r));
            if (label != null && !label.isEmpty()) {
                g.setFont(new Font(Font.SANS_SERIF, Font.PLAIN, 10));
                g.drawString(label, (float) (px(x) - r), (float) (py(y) + r + 11));
            }
        }

        private void ball(Graphics2D g, double x, double y, double z) {
            double r = Math.max(3, BALL_R * scale) * (1 + Math.min(1, Math.max(0, z)));
            g.setColor(BALL);
            g.fill(new Ellipse2D.Double(px(x) - r, py(y) - r, 2 * r, 2 * r));
            if (z > 0.03) {
                g.setColor(Color.WHITE);
                g.setFont(new Font(Font.SANS_SERIF, Font.PLAIN, 10));
                g.drawString(String.format("z %.2f m", z), (float) (px(x) + r + 3), (float) py(y));
            }
        }

        private String drawTruth(Graphics2D g, skuba.ground_truth_t m) {
            for (skuba.sim_robot_state_t r : m.robots) {
                robot(g, r.x, r.y, r.theta, r.robot_id, r.team == 0 ? BLUE : YELLOW, null);
            }
            ball(g, m.ball_x, m.ball_y, m.ball_z);
            return String.format("%s: ground truth, %d robots, t = %.3f s", cd.name, m.robots.length, m.utime * 1e-6);
        }

        private String drawVision(Graphics2D g, skuba.vision_detection_t m) {
            for (skuba.vision_robot_t r : m.robots_blue) {
                robot(g, r.x * 1e-3, r.y * 1e-3, r.orientation, r.robot_id, BLUE, null);
            }
            for (skuba.vision_robot_t r : m.robots_yellow) {
                robot(g, r.x * 1e-3, r.y * 1e-3, r.orientation, r.robot_id, YELLOW, null);
            }
            for (skuba.vision_ball_t b : m.balls) {
                ball(g, b.x * 1e-3, b.y * 1e-3, b.z * 1e-3);
            }
            return String.format("%s: camera %d, frame %d (the latest camera's frame)", cd.name, m.camera_id,
                                 m.frame_number);
        }

        private String drawAi(Graphics2D g, skuba.ai_debug_t m) {
            Color c = m.team == 0 ? BLUE : YELLOW;
            Color light = m.team == 0 ? new Color(0x8f, 0xb3, 0xff) : new Color(0xff, 0xe6, 0x80);
            for (skuba.ai_robot_debug_t r : m.robots) {
                int n = Math.min(r.path_x.length, r.path_y.length);
                if (n > 1) {
                    Path2D.Double p = new Path2D.Double();
                    p.moveTo(px(r.path_x[0]), py(r.path_y[0]));
                    for (int i = 1; i < n; ++i) {
                        p.lineTo(px(r.path_x[i]), py(r.path_y[i]));
                    }
                    g.setColor(light);
                    g.setStroke(new BasicStroke(1.5f, BasicStroke.CAP_BUTT, BasicStroke.JOIN_ROUND, 1f,
                                                new float[] {5f, 4f}, 0f));
                    g.draw(p);
                }
                g.setStroke(new BasicStroke(2f));
                g.setColor(light);
                double tx = px(r.target_x), ty = py(r.target_y);
                g.draw(new java.awt.geom.Line2D.Double(tx - 5, ty - 5, tx + 5, ty + 5));
                g.draw(new java.awt.geom.Line2D.Double(tx - 5, ty + 5, tx + 5, ty - 5));
                if (n > 0) { // the path starts at the robot
                    String label = r.role + (r.kick != 0 ? " / " + (r.kick == 2 ? "chip " : "kick ") + r.note : "");
                    robot(g, r.path_x[0], r.path_y[0], r.target_theta, r.robot_id, c, label);
                }
            }
            ball(g, m.ball_x, m.ball_y, 0);
            return String.format("%s: %s play \"%s\"%s, %d robots", cd.name, m.team == 0 ? "blue" : "yellow", m.play,
                                 m.ours ? " (ours)" : "", m.robots.length);
        }
    }
}
